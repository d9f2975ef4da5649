// The catalogue of docs/errors.md, "Experiment files", "Options of run, validate and merge"
// and "Shard folders": one test per entry. Each bad experiment is refused by `mbobs validate`
// and by `mbobs run` (before anything runs: no output folder appears) with one line on stderr
// naming the file, the JSON path, what was expected and what was found; exit code 2.
#include <fstream>

#include <catch2/catch.hpp>

#include "support.hpp"

using namespace runner_test;
using nlohmann::json;

namespace {

/// `study` is refused by validate and by run with a message holding every part.
void refused(const json& study, const std::vector<std::string>& parts) {
  Sandbox box;
  box.write("bad.json", study);
  INFO(study.dump());
  checkOneLineError(box.run("validate bad.json"), parts);
  checkOneLineError(box.run("run bad.json --out out"), parts);
  CHECK(box.files() == std::vector<std::string>{"bad.json"});
}

void refusedText(const std::string& text, const std::vector<std::string>& parts) {
  Sandbox box;
  box.writeText("bad.json", text);
  checkOneLineError(box.run("validate bad.json"), parts);
  checkOneLineError(box.run("run bad.json --out out"), parts);
  CHECK(box.files() == std::vector<std::string>{"bad.json"});
}

// smallStudy() with errorEKF's (filter 0's) parameters replaced by `parameters`, and where the
// runner's message about them starts.
json errorEkfWith(const json& parameters) {
  json study = smallStudy();
  study["filters"][0]["parameters"] = parameters;
  return study;
}
const std::string kErrorEkfAt = "bad.json: /filters/0/parameters: filter 'errorEKF' on sensor set 'gyro coupler': ";

json sensor(json study, const char* key, const json& value) {
  study["sensor_sets"][0]["sensors"][0][key] = value;
  return study;
}

}  // namespace

TEST_CASE("errors: a missing experiment file", "[runner][errors]") {
  Sandbox box;
  checkOneLineError(box.run("validate nothere.json"), {"nothere.json: cannot read: No such file or directory"});
  checkOneLineError(box.run("run nothere.json --out out"), {"nothere.json: cannot read"});
  CHECK(box.files().empty());
  fs::create_directory(box.work / "folder.json");
  checkOneLineError(box.run("validate folder.json"), {"folder.json: cannot read: it is a folder, not a file"});
  checkOneLineError(box.run("run folder.json --out out"), {"folder.json: cannot read: it is a folder, not a file"});
  checkOneLineError(box.run("validate /dev/zero"), {"/dev/zero: cannot read: it is not a regular file (a character device)"});
  CHECK(box.files() == std::vector<std::string>{"folder.json"});
}

TEST_CASE("errors: malformed JSON, with line and column", "[runner][errors]") {
  refusedText("{\n  \"name\": \"x\",\n  \"dt\": ,\n}", {"bad.json: not valid JSON: ", "line 3, column 9"});
}

TEST_CASE("errors: a number beyond the range of a double", "[runner][errors]") {
  refusedText("{\"name\": \"x\",\n \"dt\": 1e999}",
              {"bad.json: not valid JSON: at line 2, column 8: expected a finite number, got 1e999 (a number "
               "beyond the range of a double)"});
}

TEST_CASE("errors: nesting deeper than 256 arrays and objects", "[runner][errors]") {
  // 100,000 levels: enough to overflow the stack of the JSON library's recursive dump, copy or
  // comparison if it were accepted.
  refusedText("{\"name\": " + std::string(100000, '[') + std::string(100000, ']') + "}",
              {"bad.json: not valid JSON: at line 1, column 265: expected arrays and objects nested at most 256 "
               "deep, got deeper nesting"});
}

TEST_CASE("errors: a key given twice in one object", "[runner][errors]") {
  refusedText(R"({"name": "a", "sensor_sets": [{"name": "s", "name": "t"}]})",
              {"bad.json: /sensor_sets/0/name: key given twice"});
}

TEST_CASE("errors: the document is not an object", "[runner][errors]") {
  refusedText("[1, 2]", {"bad.json: expected a JSON object at the top level, got array [1,2]"});
}

TEST_CASE("errors: an unknown key, with the nearest valid key", "[runner][errors]") {
  json study = smallStudy();
  study["duraton"] = study["duration"];
  study.erase("duration");
  refused(study, {"bad.json: /duraton: unknown key 'duraton'; did you mean 'duration'?", "expected one of: name,"});
  json nested = smallStudy();
  nested["sensor_sets"][1]["sensor"] = nested["sensor_sets"][1]["sensors"];
  nested["sensor_sets"][1].erase("sensors");
  refused(nested, {"bad.json: /sensor_sets/1/sensor: unknown key 'sensor'; did you mean 'sensors'?"});
  json output = smallStudy();
  output["output"]["plot"] = false;
  refused(output, {"bad.json: /output/plot: unknown key 'plot'; did you mean 'plots'?"});
}

TEST_CASE("errors: a missing required key", "[runner][errors]") {
  json study = smallStudy();
  study.erase("dt");
  refused(study, {"bad.json: /dt: missing required key (expected the filter step in seconds)"});
  json noPlugin = smallStudy();
  noPlugin["filters"][1].erase("plugin");
  refused(noPlugin, {"bad.json: /filters/1/plugin: missing required key"});
  json noSets = smallStudy();
  noSets.erase("sensor_sets");
  refused(noSets, {"bad.json: /sensor_sets: missing required key"});
}

TEST_CASE("errors: a value of the wrong type", "[runner][errors]") {
  json study = smallStudy();
  study["dt"] = "0.005";
  refused(study, {"bad.json: /dt: expected a positive number of seconds, got string \"0.005\""});
  json set = smallStudy();
  set["sensor_sets"][0]["sensors"] = json::object();
  refused(set, {"bad.json: /sensor_sets/0/sensors: expected a non-empty array of sensors, got an empty object"});
  json plots = smallStudy();
  plots["output"]["plots"] = "yes";
  refused(plots, {"bad.json: /output/plots: expected true or false, got string \"yes\""});
  json parameters = smallStudy();
  parameters["filters"][0]["parameters"] = json::array({1});
  refused(parameters, {"bad.json: /filters/0/parameters: expected an object of filter parameters, got array [1]"});
}

TEST_CASE("errors: a zero or negative dt", "[runner][errors]") {
  json zero = smallStudy();
  zero["dt"] = 0;
  refused(zero, {"bad.json: /dt: expected a positive number of seconds, got number 0"});
  json negative = smallStudy();
  negative["dt"] = -0.005;
  refused(negative, {"bad.json: /dt: expected a positive number of seconds, got number -0.005"});
}

TEST_CASE("errors: a zero or negative duration", "[runner][errors]") {
  json study = smallStudy();
  study["duration"] = -1;
  refused(study, {"bad.json: /duration: expected a positive number of seconds, got number -1"});
}

TEST_CASE("errors: a duration shorter than dt", "[runner][errors]") {
  json study = smallStudy();
  study["duration"] = 0.001;
  refused(study, {"bad.json: /duration: expected at least dt = 0.005 s (one filter step), got number 0.001"});
}

TEST_CASE("errors: more than 1e7 steps", "[runner][errors]") {
  json study = smallStudy();
  study["duration"] = 1e6;
  refused(study, {"bad.json: /duration: expected at most 1e7 steps of dt"});
}

TEST_CASE("errors: repetitions and timing repetitions out of range", "[runner][errors]") {
  json zero = smallStudy();
  zero["repetitions"] = 0;
  refused(zero, {"bad.json: /repetitions: expected an integer from 1 to 1000000, got number 0"});
  json fraction = smallStudy();
  fraction["timing_repetitions"] = 2.5;
  refused(fraction, {"bad.json: /timing_repetitions: expected an integer from 1 to 1000, got number 2.5"});
}

TEST_CASE("errors: a grid of more than 1e7 runs", "[runner][errors]") {
  json study = smallStudy();  // 2 sensor sets x 2 filters
  study["repetitions"] = 1000000;
  study["model_errors"] = json::parse(R"([{"name": "a", "kinds": ["gravity"]}, {"name": "b", "kinds": []},
                                          {"name": "c", "kinds": ["initial_position"]}])");
  refused(study, {"bad.json: /repetitions: expected a grid of at most 10000000 runs (model errors x sensor sets x "
                  "filters x repetitions), got more"});
  study["model_errors"].erase(2);  // 8e6 runs: accepted by the reader
  Sandbox box;
  box.write("big.json", study);
  CHECK_FALSE(contains(box.run("validate big.json").err, "expected a grid"));
}

TEST_CASE("errors: a negative seed", "[runner][errors]") {
  json study = smallStudy();
  study["seed"] = -3;
  refused(study, {"bad.json: /seed: expected a non-negative integer (below 2^64), got number -3"});
}

TEST_CASE("errors: an empty list of sensor sets, sensors or filters", "[runner][errors]") {
  json study = smallStudy();
  study["filters"] = json::array();
  refused(study, {"bad.json: /filters: expected a non-empty array of filters, got an empty array"});
  json sensors = smallStudy();
  sensors["sensor_sets"][0]["sensors"] = json::array();
  refused(sensors, {"bad.json: /sensor_sets/0/sensors: expected a non-empty array of sensors, got an empty array"});
}

TEST_CASE("errors: two sensor sets, filters or model errors of one name", "[runner][errors]") {
  json sets = smallStudy();
  sets["sensor_sets"][1]["name"] = "gyro coupler";
  refused(sets, {"bad.json: /sensor_sets/1/name: expected a name no other sensor set has, got \"gyro coupler\""});
  json filters = smallStudy();
  filters["filters"][1]["plugin"] = "errorEKF";
  refused(filters, {"bad.json: /filters/1: expected a filter \"name\" no other filter has, got \"errorEKF\""});
  json errors = smallStudy();
  errors["model_errors"] = json::parse(R"([{"kinds": ["gravity"]}, {"kinds": ["gravity"], "scale": 1}])");
  refused(errors, {"bad.json: /model_errors/1: two model-error entries are called \"gravity\""});
}

TEST_CASE("errors: a negative sigma", "[runner][errors]") {
  refused(sensor(smallStudy(), "sigma", -0.1),
          {"bad.json: /sensor_sets/0/sensors/0/sigma: expected a non-negative number, got number -0.1"});
}

TEST_CASE("errors: a sampling period that is not a multiple of dt", "[runner][errors]") {
  refused(sensor(smallStudy(), "period_s", 0.007),
          {"bad.json: /sensor_sets/0/sensors/0/period_s: expected a multiple of dt = 0.005 s (or 0 for every step), "
           "got number 0.007"});
  refused(sensor(smallStudy(), "period_s", -0.01),
          {"bad.json: /sensor_sets/0/sensors/0/period_s: expected a non-negative number of seconds"});
}

TEST_CASE("errors: a std_scale (kappa) that is not positive or does not fit the channels", "[runner][errors]") {
  refused(sensor(smallStudy(), "std_scale", 0),
          {"bad.json: /sensor_sets/0/sensors/0/std_scale: expected a positive number or an array of positive numbers"});
  refused(sensor(smallStudy(), "std_scale", json::array({1, 2})),
          {"bad.json: /sensor_sets/0/sensors/0/std_scale: expected 1 value (the sensor has 1 channel), got 2 values"});
}

TEST_CASE("errors: an override's std_scale for no sensor of its sets, not positive, or not fitting the channels",
          "[runner][errors]") {
  const auto withOverride = [](const json& override) {
    json study = smallStudy();
    study["filters"][0]["overrides"] = json::array({override});
    return study;
  };
  refused(withOverride(json::parse(R"({"sensor_sets": ["gyro coupler"], "std_scale": {"gyroscope:coupler": 0}})")),
          {"bad.json: /filters/0/overrides/0/std_scale/gyroscope:coupler: expected a positive number or an array"});
  refused(withOverride(json::parse(R"({"sensor_sets": ["gyro coupler"], "std_scale": {"gyroscope:couple": 2}})")),
          {"bad.json: /filters/0/overrides/0/std_scale: expected the label of a sensor of set \"gyro coupler\" "
           "(\"gyroscope:coupler\"), got \"gyroscope:couple\"; did you mean \"gyroscope:coupler\"?"});
  refused(withOverride(json::parse(R"({"sensor_sets": ["gyro coupler"], "std_scale": {"gyroscope:coupler": [1, 2]}})")),
          {"bad.json: /filters/0/overrides/0/std_scale/gyroscope:coupler: expected 1 value (the sensor has 1 "
           "channel), got 2 values"});
  refused(withOverride(json::parse(R"({"sensor_sets": ["gyro coupler"], "std_scale": []})")),
          {"bad.json: /filters/0/overrides/0/std_scale: expected an object {\"<sensor label>\": κ, ...}"});
  refused(withOverride(json::parse(R"({"sensor_sets": ["gyro coupler"]})")),
          {"bad.json: /filters/0/overrides/0/parameters: missing required key (expected an object of filter "
           "parameters, or a \"std_scale\")"});
}

TEST_CASE("errors: an unknown model, sensor or filter plugin, with the nearest name", "[runner][errors]") {
  json model = smallStudy();
  model["model"]["plugin"] = "furbar";
  refused(model, {"bad.json: /model/plugin: expected the name of a model plugin (", "got \"furbar\"; did you mean 'fourbar'?"});
  refused(sensor(smallStudy(), "plugin", "gyroscop"),
          {"bad.json: /sensor_sets/0/sensors/0/plugin: expected the name of a sensor plugin", "did you mean 'gyroscope'?"});
  json filter = smallStudy();
  filter["filters"][1]["plugin"] = "DEFK";
  refused(filter, {"bad.json: /filters/1/plugin: expected the name of a filter plugin", "got \"DEFK\"; did you mean 'DEKF'?"});
}

TEST_CASE("errors: a sensor attached to a body the model does not have", "[runner][errors]") {
  refused(sensor(smallStudy(), "attach", "wheel"),
          {"bad.json: /sensor_sets/0/sensors/0: ", "'wheel'", "coupler"});
  refused(sensor(smallStudy(), "attach", "couple"), {"bad.json: /sensor_sets/0/sensors/0: ", "did you mean 'coupler'?"});
}

TEST_CASE("errors: a sensor parameter the sensor plugin does not know", "[runner][errors]") {
  refused(sensor(smallStudy(), "sigm", 0.1),
          {"bad.json: /sensor_sets/0/sensors/0: ", "unknown key 'sigm'", "did you mean 'sigma'?"});
  refused(sensor(smallStudy(), "std_scal", 2),
          {"bad.json: /sensor_sets/0/sensors/0: ", "unknown key 'std_scal'", "did you mean 'std_scale'?"});
  // A control byte in the key is shown as \xNN, and mbobs still finds its own key for it.
  refused(sensor(smallStudy(), "std_scal\te", 2),
          {"bad.json: /sensor_sets/0/sensors/0: ", "unknown key 'std_scal\\x09e'", "did you mean 'std_scale'?"});
}

TEST_CASE("errors: a filter parameter the filter refuses", "[runner][errors]") {
  json study = smallStudy();
  study["filters"][0]["parameters"] = {{"transition_noise_zpp", -1.0}};
  refused(study, {"bad.json: /filters/0/parameters: filter 'errorEKF' on sensor set 'gyro coupler': ", "transition_noise_zpp"});
  json unknown = smallStudy();
  unknown["filters"][1]["parameters"] = {{"init_var_zz", 1.0}};
  refused(unknown, {"bad.json: /filters/1/parameters: filter 'DEKF'", "init_var_zz"});
}

TEST_CASE("errors: an errorEKF option out of its choices", "[runner][errors]") {
  refused(errorEkfWith({{"update", "sequentail"}}),
          {kErrorEkfAt, "parameters/update: expected \"batch\" or \"sequential\", got \"sequentail\""});
  refused(errorEkfWith({{"start_acceleration", "measured"}}),
          {kErrorEkfAt, "parameters/start_acceleration: expected \"zero\" or \"given\", got \"measured\""});
  refused(errorEkfWith({{"correction", "second_order"}}),
          {kErrorEkfAt, "parameters/correction: expected \"first_order\", \"projected\" or \"position_problem\", got \"second_order\""});
  refused(errorEkfWith({{"update", 1}}), {kErrorEkfAt, "parameters/update: expected a string, got number 1"});
}

TEST_CASE("errors: excluded_dofs that are not DOFs of the model", "[runner][errors]") {
  refused(errorEkfWith({{"excluded_dofs", "x1"}}), {kErrorEkfAt, "parameters/excluded_dofs: expected an array of coordinate names, got string \"x1\""});
  refused(errorEkfWith({{"excluded_dofs", {1}}}), {kErrorEkfAt, "parameters/excluded_dofs/0: expected a coordinate name (string), got number 1"});
  refused(errorEkfWith({{"excluded_dofs", {"no_such"}}}), {kErrorEkfAt, "parameters/excluded_dofs/0: ", "no_such"});
  refused(errorEkfWith({{"excluded_dofs", {"x1"}}}), {kErrorEkfAt, "parameters/excluded_dofs/0: 'x1' is not an independent coordinate (DOF) of model 'fourbar'"});
  refused(errorEkfWith({{"excluded_dofs", {"theta"}}}), {kErrorEkfAt, "parameters/excluded_dofs: every DOF is excluded"});
}

TEST_CASE("errors: an errorEKF penalty that is not positive, or not for ALI3-P, a sparse_tangent out of its choices, or not for ALI3-P", "[runner][errors]") {
  refused(errorEkfWith({{"penalty", -1.0}}), {kErrorEkfAt, "parameters/penalty: expected a positive number, got -1"});
  refused(errorEkfWith({{"penalty", 1e10}, {"formulation", "matrixr"}}),
          {kErrorEkfAt, "parameters/penalty: expected no penalty with \"formulation\": \"matrixr\" (the penalty α is ALI3-P's), got one"});
  refused(errorEkfWith({{"sparse_tangent", "qr"}}),
          {kErrorEkfAt, "parameters/sparse_tangent: expected \"auto\", \"cholesky\" or \"lu\", got \"qr\""});
  refused(errorEkfWith({{"sparse_tangent", "lu"}, {"formulation", "matrixr"}}),
          {kErrorEkfAt, "parameters/sparse_tangent: expected no sparse_tangent with \"formulation\": \"matrixr\" (it is ALI3-P's "
               "tangent matrix), got one"});
}

TEST_CASE("errors: an errorEKF transition out of its choices, a refresh without a linearisation or below 1, quasi_static_dofs without excluded DOFs", "[runner][errors]") {
  refused(errorEkfWith({{"transition", "linear"}}),
          {kErrorEkfAt, "parameters/transition: expected \"kinematic\", \"dynamic\" or \"exact\", got \"linear\""});
  refused(errorEkfWith({{"sensitivity_refresh_steps", 5}}),
          {kErrorEkfAt, "parameters/sensitivity_refresh_steps: expected no sensitivity_refresh_steps without \"transition\": "
               "\"dynamic\" or quasi_static_dofs (it paces their linearisation), got one"});
  refused(errorEkfWith({{"transition", "dynamic"}, {"sensitivity_refresh_steps", 0}}),
          {kErrorEkfAt, "parameters/sensitivity_refresh_steps: expected an integer ≥ 1, got 0"});
  refused(errorEkfWith({{"transition", "dynamic"}, {"sensitivity_refresh_steps", 2.5}}),
          {kErrorEkfAt, "parameters/sensitivity_refresh_steps: expected an integer, got number 2.5"});
  refused(errorEkfWith({{"linearisation_refresh_steps", 0}, {"correction", "position_problem"}}),
          {kErrorEkfAt, "parameters/linearisation_refresh_steps: expected an integer ≥ 1, got 0"});
  refused(errorEkfWith({{"linearisation_refresh_steps", 5}}),
          {kErrorEkfAt, "parameters/linearisation_refresh_steps: expected 1 with \"correction\": \"first_order\" (it "
               "corrects through R at every step with readings, so the linearisation is fresh anyway), got 5"});
  refused(errorEkfWith({{"quasi_static_dofs", {"theta"}}}),
          {kErrorEkfAt, "parameters/quasi_static_dofs: expected excluded_dofs to move (the quasi-static response is that of the "
               "excluded DOFs), got none"});
  refused(errorEkfWith({{"quasi_static_dofs", {"x1"}}}),
          {kErrorEkfAt, "parameters/quasi_static_dofs/0: 'x1' is not an independent coordinate (DOF) of model 'fourbar'"});
}

TEST_CASE("errors: a gate_chi2 that is not positive, or on a filter without gates", "[runner][errors]") {
  refused(sensor(smallStudy(), "gate_chi2", -1),
          {"bad.json: /sensor_sets/0/sensors/0/gate_chi2: expected a positive number (chi-square threshold per channel, "
           "1 degree of freedom; leave it out for no gate), got number -1"});
  refused(sensor(smallStudy(), "gate_chi2", "9"),
          {"bad.json: /sensor_sets/0/sensors/0/gate_chi2: expected a positive number", "got string \"9\""});
  json ukf = sensor(smallStudy(), "gate_chi2", 9);
  ukf["filters"][1]["plugin"] = "UKF";
  refused(ukf, {"bad.json: /filters/1/parameters: filter 'UKF' on sensor set 'gyro coupler': ",
                "filter 'UKF': measurement gates (gate_chi2) are not supported by this filter"});
}

TEST_CASE("errors: a UKF integrator out of its choices, or a penalty without ALI3-P", "[runner][errors]") {
  const auto ukfWith = [](const json& parameters) {
    json study = smallStudy();
    study["filters"][1] = {{"plugin", "UKF"}, {"parameters", parameters}};
    return study;
  };
  const std::string at = "bad.json: /filters/1/parameters: filter 'UKF' on sensor set 'gyro coupler': ";
  refused(ukfWith({{"integrator", "rk4"}}),
          {at, "parameters/integrator: expected \"trapezoidal\", \"euler\" or \"ali3p\", got \"rk4\""});
  refused(ukfWith({{"penalty", 1e10}}),
          {at, "parameters/penalty: expected no penalty with \"integrator\": \"trapezoidal\" (the penalty α is "
               "ALI3-P's), got one"});
  refused(ukfWith({{"integrator", "ali3p"}, {"penalty", -1}}), {at, "parameters/penalty: expected a positive number"});
}

TEST_CASE("errors: an unknown truth_formulation", "[runner][errors]") {
  json study = smallStudy();
  study["truth_formulation"] = "rk4";
  refused(study, {"bad.json: /truth_formulation: expected one of matrixr, matrixr-euler, lagrange-baumgarte, ali3p, "
                  "ali3p-dense, ali3p-sparse, got \"rk4\""});
  study["truth_formulation"] = 4;
  refused(study, {"bad.json: /truth_formulation: expected a string, got number 4"});
}

TEST_CASE("errors: a sensor label or log column that cannot name a CSV column, or is used twice", "[runner][errors]") {
  refused(sensor(smallStudy(), "label", "gyro, coupler"),
          {"bad.json: /sensor_sets/0/sensors/0/label: expected a sensor label without ',', '\"' or line breaks (it "
           "names CSV columns), got \"gyro, coupler\""});
  refused(sensor(smallStudy(), "label", ""), {"bad.json: /sensor_sets/0/sensors/0/label: expected a non-empty string"});
  // The default label "<plugin>:<attach>" names CSV columns too (a fuzz finding: it was refused only
  // when the resolved experiment was read back).
  refused(sensor(smallStudy(), "plugin", "g,roscope"),
          {"bad.json: /sensor_sets/0/sensors/0/plugin: expected a plugin name without ',', '\"' or line breaks"});
  refused(sensor(smallStudy(), "attach", "coupler\n"),
          {"bad.json: /sensor_sets/0/sensors/0/attach: expected an attachment name (or give the sensor a \"label\") "
           "without ','"});
  refused(sensor(smallStudy(), "log_columns", json::array()),
          {"bad.json: /sensor_sets/0/sensors/0/log_columns: expected an array of log column names, one per channel, got "
           "an empty array"});
  refused(sensor(smallStudy(), "log_columns", {"rate\n"}),
          {"bad.json: /sensor_sets/0/sensors/0/log_columns/0: expected a log column name without"});
  json twice = smallStudy();
  twice["sensor_sets"][0]["sensors"].push_back({{"plugin", "gyroscope"}, {"attach", "rocker"}, {"label", "g"}});
  twice["sensor_sets"][0]["sensors"][0]["label"] = "g";
  refused(twice, {"bad.json: /sensor_sets/0/sensors/1/label: expected a label no other sensor of the set has, got \"g\""});
  json columns = smallStudy();
  columns["sensor_sets"][0]["sensors"].push_back({{"plugin", "gyroscope"}, {"attach", "rocker"}, {"log_columns", {"w"}}});
  columns["sensor_sets"][0]["sensors"][0]["log_columns"] = {"w"};
  refused(columns, {"bad.json: /sensor_sets/0/sensors/1/log_columns/0: expected a column name no other channel of the "
                    "set has, got \"w\""});
}

TEST_CASE("errors: a log section that is not an object, has unknown keys or goes with repetitions", "[runner][errors]") {
  json study = smallStudy();
  study["log"] = "log.csv";
  refused(study, {"bad.json: /log: expected an object {\"file\": ..., \"truth\": true|false}, got string \"log.csv\""});
  study["log"] = {{"fille", "log.csv"}};
  refused(study, {"bad.json: /log/fille: unknown key 'fille'; did you mean 'file'?"});
  study["log"] = {{"truth", true}};
  refused(study, {"bad.json: /log/file: missing required key (expected the recorded log's CSV file)"});
  study["log"] = {{"file", "log.csv"}, {"truth", "yes"}};
  refused(study, {"bad.json: /log/truth: expected true or false, got string \"yes\""});
  study["log"] = {{"file", "log.csv"}};
  refused(study, {"bad.json: /repetitions: expected 1 with a \"log\" (a log holds one realisation of the readings), got 2"});
}

TEST_CASE("errors: truth_parameters that are not an object or that the plugin refuses", "[runner][errors]") {
  json model = smallStudy();
  model["model"]["truth_parameters"] = 9.81;
  refused(model, {"bad.json: /model/truth_parameters: expected an object of model parameters for the true model, got "
                  "number 9.81"});
  model["model"]["truth_parameters"] = {{"gravity", -9.81}};
  refused(model, {"bad.json: /model", "unknown key 'gravity'"});
  refused(sensor(smallStudy(), "truth_parameters", json::array()),
          {"bad.json: /sensor_sets/0/sensors/0/truth_parameters: expected an object of sensor parameters for the "
           "truth-side sensor, got an empty array"});
  refused(sensor(smallStudy(), "truth_parameters", {{"sigm", 0.1}}),
          {"bad.json: /sensor_sets/0/sensors/0", "unknown key 'sigm'; did you mean 'sigma'?"});
}

TEST_CASE("errors: a model parameter the model refuses", "[runner][errors]") {
  json study = smallStudy();
  study["model"]["parameters"] = {{"gravity", -9.81}};
  refused(study, {"bad.json: /model: ", "gravity"});
}

TEST_CASE("errors: vehicle parameters the vehicle model refuses", "[runner][errors]") {
  // The vehicle's own checks are tested in tests/vehicle/inputs_test.cpp; here they reach the
  // user through an experiment, with the file and the JSON path in front.
  const auto vehicle = [](const json& parameters, const char* key = "parameters") {
    json study = smallStudy();
    study["model"] = {{"plugin", "vehicle"}, {key, parameters}};
    return study;
  };
  refused(vehicle({{"chassis_mass", 400}}),
          {"bad.json: /model: plugin 'vehicle': ", "unknown key 'chassis_mass'; did you mean 'chassis_mass_kg'?"});
  refused(vehicle({{"chassis_mass_kg", -400}}),
          {"bad.json: /model: plugin 'vehicle': vehicle parameters/chassis_mass_kg: expected a positive number, got -400"});
  refused(vehicle({{"chassis_mass_kg", "heavy"}}, "truth_parameters"),
          {"bad.json: /model", "chassis_mass_kg: expected a number, got string \"heavy\""});
  refused(vehicle({{"maneuver", "/nonexistent/m.csv"}}),
          {"bad.json: /model: plugin 'vehicle': ", "/nonexistent/m.csv: cannot open the maneuver file"});
}

TEST_CASE("errors: an unknown model error, with the nearest name", "[runner][errors]") {
  json study = smallStudy();
  study["model_errors"]["kinds"][0] = "gravty";
  refused(study, {"bad.json: /model_errors/kinds/0: expected a model error (gravity,", "got \"gravty\"; did you mean 'gravity'?"});
}

TEST_CASE("errors: a filter's sensor set or override that names no sensor set", "[runner][errors]") {
  json only = smallStudy();
  only["filters"][0]["sensor_sets"] = {"gyro couple"};
  refused(only, {"bad.json: /filters/0/sensor_sets/0: expected the name of a sensor set (gyro coupler, encoder crank), "
                 "got \"gyro couple\"; did you mean 'gyro coupler'?"});
  json override = smallStudy();
  override["filters"][0]["overrides"] = json::parse(R"([{"sensor_sets": ["encoder"], "parameters": {}}])");
  refused(override, {"bad.json: /filters/0/overrides/0/sensor_sets/0: expected the name of a sensor set"});
}

TEST_CASE("errors: two overrides of one filter on the same sensor set", "[runner][errors]") {
  json study = smallStudy();
  study["filters"][0]["overrides"] = json::parse(R"([{"sensor_sets": ["gyro coupler"], "parameters": {}},
                                                     {"sensor_sets": ["gyro coupler"], "parameters": {}}])");
  refused(study, {"bad.json: /filters/0/overrides/1/sensor_sets/0: sensor set \"gyro coupler\" already has an override"});
}

TEST_CASE("errors: bad --jobs and --shard values", "[runner][errors]") {
  Sandbox box;
  box.write("small.json", smallStudy());
  checkOneLineError(box.run("run small.json --jobs -1 --out out"), {"--jobs"});
  checkOneLineError(box.run("run small.json --shard 4/3 --out out"), {"--shard: expected K/N with 1 <= K <= N", "'4/3'"});
  checkOneLineError(box.run("run small.json --shard 1-3 --out out"), {"--shard", "'1-3'"});
  CHECK(box.files() == std::vector<std::string>{"small.json"});
}

TEST_CASE("errors: an output folder that exists (without --force)", "[runner][errors]") {
  Sandbox box;
  box.write("small.json", smallStudy());
  fs::create_directory(box.work / "out");
  checkOneLineError(box.run("run small.json --out out"), {"'out' exists already and was left untouched; pass --force"});
  CHECK(fs::is_empty(box.work / "out"));
}

TEST_CASE("errors: --force on a folder that is not mbobs results", "[runner][errors]") {
  Sandbox box;
  box.write("small.json", smallStudy());
  fs::create_directory(box.work / "mine");
  std::ofstream(box.work / "mine/thesis.tex") << "x";
  checkOneLineError(box.run("run small.json --out mine --force"),
                    {"'mine' is not empty and holds no manifest.json", "not replaced even with --force"});
  CHECK(fs::exists(box.work / "mine/thesis.tex"));
}

TEST_CASE("errors: --out names a file", "[runner][errors]") {
  Sandbox box;
  box.write("small.json", smallStudy());
  checkOneLineError(box.run("run small.json --out small.json"), {"'small.json' exists and is not a folder"});
}

TEST_CASE("errors: merge of folders that are not results folders", "[runner][errors]") {
  Sandbox box;
  fs::create_directory(box.work / "empty");
  checkOneLineError(box.run("merge empty --out merged"), {"'empty' holds no manifest.json and results.json"});
  checkOneLineError(box.run("merge nowhere --out merged"), {"'nowhere' is not a folder"});
  CHECK_FALSE(fs::exists(box.work / "merged"));
}

TEST_CASE("errors: merge: a shard missing, given twice, foreign or incomplete", "[runner][errors]") {
  Sandbox box;
  json study = smallStudy();
  study["duration"] = 0.1;
  study["repetitions"] = 1;
  box.write("small.json", study);
  for (const char* k : {"1", "2"}) REQUIRE(box.run(std::string("run small.json --shard ") + k + "/2 --out s" + k).exitCode == 0);
  study["seed"] = 99;
  box.write("other.json", study);
  REQUIRE(box.run("run other.json --shard 2/2 --out foreign").exitCode == 0);
  checkOneLineError(box.run("merge s1 --out m"), {"merge: shard 2/2 missing"});
  checkOneLineError(box.run("merge s1 s1 s2 --out m"), {"merge: 's1' and 's1' are both shard 1/2"});
  checkOneLineError(box.run("merge s1 foreign --out m"),
                    {"merge: 'foreign' is not a shard of the same experiment as 's1' (their resolved experiments"});
  json results = readJson(box.work / "s2/results.json");
  results["complete"] = false;
  std::ofstream(box.work / "s2/results.json") << results.dump();
  checkOneLineError(box.run("merge s1 s2 --out m"), {"merge: 's2' is incomplete (that run was interrupted); run its shard again"});
  CHECK_FALSE(fs::exists(box.work / "m"));
}

TEST_CASE("errors: control bytes of a name from the file are shown as hexadecimal escapes, never sent to the terminal",
          "[runner][errors]") {
  json study = smallStudy();
  study["filters"][0]["sensor_sets"] = {"gyro\x1b]0;pwned\x07\ttab"};
  Sandbox box;
  box.write("bad.json", study);
  const auto r = box.run("validate bad.json");
  checkOneLineError(r, {"got \"gyro\\x1b]0;pwned\\x07\\x09tab\""});
  for (const char c : r.err) CHECK((static_cast<unsigned char>(c) >= 0x20 || c == '\n'));
  // The summary lines on stdout print the experiment's name the same way.
  json named = smallStudy();
  named["name"] = "x\x1b[2Jy";
  named["duration"] = 0.05;
  named["repetitions"] = 1;
  box.write("named.json", named);
  for (const std::string command : {"validate named.json", "run named.json --out out"}) {
    const auto ok = box.run(command);
    INFO(command << ": " << ok.out);
    CHECK(ok.exitCode == 0);
    CHECK(contains(ok.out, "x\\x1b[2Jy"));
    for (const char c : ok.out) CHECK((static_cast<unsigned char>(c) >= 0x20 || c == '\n'));
  }
}

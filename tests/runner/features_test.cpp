// Runner features for studies that are not simulated linkages only: ${experiment_dir}, truth
// parameters (the real system differs from the observer's model), model outputs and their
// RMSE, the horizontal position RMSE, per-sensor χ² gates, and recorded logs (record-log, replay
// bit for bit, every refusal of a bad log, the model's inputs). On the four-bar and the pendulum
// chain, and the shipped vehicle log.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>

#include "mbobs/runner/execution.hpp"
#include "mbobs/runner/experiment.hpp"
#include "mbobs/runner/report.hpp"
#include "support.hpp"

using namespace runner_test;
using nlohmann::json;

namespace {

/// The four-bar with a gyroscope every step and an encoder every 10th (multirate).
json multirateStudy() {
  return json::parse(R"({
    "name": "multirate",
    "model": {"plugin": "fourbar"},
    "model_errors": {"kinds": ["gravity", "initial_position"]},
    "sensor_sets": [{"name": "gyro+encoder", "sensors": [
      {"plugin": "gyroscope", "attach": "coupler"},
      {"plugin": "encoder", "attach": "crank", "period_s": 0.05}]}],
    "filters": [{"plugin": "errorEKF"}, {"plugin": "DEKF"}],
    "dt": 0.005, "duration": 1, "seed": 3, "timing_repetitions": 1,
    "output": {"plots": false}
  })");
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

std::string joined(const std::vector<std::string>& parts) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? "," : "") + parts[i];
  return out;
}

/// The accuracy figures of every run (everything but cost and files), for bit-for-bit comparison.
json accuracy(const json& results) {
  json out = json::array();
  for (const auto& run : results["runs"])
    out.push_back({run["filter"], run["rmse"], run["uncorrected_rmse"], run["consistency"], run["health"],
                   run["status"]});
  return out;
}

std::string fixtures() { return std::string("--plugins ") + MBOBS_RUNNER_FIXTURE_DIR; }

// Every number of `a` and `b` agrees within `relative` of the larger (integers exactly), every
// other value is equal, at the same places.
void checkClose(const json& a, const json& b, double relative, const std::string& path = "") {
  INFO(path);
  if (a.is_number_float() || b.is_number_float()) {
    REQUIRE(a.is_number());
    REQUIRE(b.is_number());
    const double x = a.get<double>(), y = b.get<double>();
    CHECK(std::abs(x - y) <= relative * std::max(std::abs(x), std::abs(y)));
  } else if (a.is_structured()) {
    REQUIRE(b.type() == a.type());
    REQUIRE(b.size() == a.size());
    if (a.is_array())
      for (std::size_t i = 0; i < a.size(); ++i) checkClose(a[i], b[i], relative, path + "/" + std::to_string(i));
    else
      for (auto it = a.begin(); it != a.end(); ++it) {
        REQUIRE(b.contains(it.key()));
        checkClose(it.value(), b[it.key()], relative, path + "/" + it.key());
      }
  } else {
    CHECK(a == b);
  }
}

}  // namespace

TEST_CASE("${experiment_dir} is replaced by the experiment file's absolute folder", "[runner][features]") {
  const json document = json::parse(R"({
    "name": "dir", "dt": 0.01, "duration": 1,
    "model": {"plugin": "m", "parameters": {"maneuver": "${experiment_dir}/drive.csv",
                                             "nested": {"files": ["${experiment_dir}", "plain"]}, "n": 3},
              "truth_parameters": {"terrain": "${experiment_dir}/../terrain/park.csv"}},
    "sensor_sets": [{"name": "s", "sensors": [{"plugin": "p", "attach": "a", "table": "${experiment_dir}/t.csv",
                                               "truth_parameters": {"bias_file": "x${experiment_dir}y"}}]}],
    "filters": [{"plugin": "f", "parameters": {"file": "${experiment_dir}/f.json"},
                 "overrides": [{"sensor_sets": ["s"], "parameters": {"other": "${experiment_dir}"}}]}]
  })");
  const auto e = mbobs::runner::parseExperiment(document, "/data/studies/car/exp.json");
  CHECK(e.directory == "/data/studies/car");
  CHECK(e.modelParameters["maneuver"] == "/data/studies/car/drive.csv");
  CHECK(e.modelParameters["nested"]["files"] == json({"/data/studies/car", "plain"}));
  CHECK(e.modelParameters["n"] == 3);
  CHECK(e.modelTruthParameters["terrain"] == "/data/studies/car/../terrain/park.csv");
  CHECK(e.sensorSets[0].sensors[0].parameters["table"] == "/data/studies/car/t.csv");
  CHECK(e.sensorSets[0].sensors[0].truthParameters["bias_file"] == "x/data/studies/cary");
  CHECK(e.filters[0].parameters["file"] == "/data/studies/car/f.json");
  CHECK(e.filters[0].overrides[0].parameters["other"] == "/data/studies/car");
  // A relative experiment path: the folder is made absolute.
  const auto relative = mbobs::runner::parseExperiment(document, "exp.json");
  CHECK(relative.directory == fs::current_path().lexically_normal().string());
  CHECK(relative.modelParameters["maneuver"] == fs::current_path().string() + "/drive.csv");
}

TEST_CASE("truth_parameters are merged over parameters for the true model and sensors only", "[runner][features]") {
  SECTION("merge patch, recursively; the resolved experiment keeps both") {
    const json document = json::parse(R"({
      "name": "merge", "dt": 0.01, "duration": 1,
      "model": {"plugin": "m", "parameters": {"a": {"b": 1, "c": 2}, "d": 4},
                "truth_parameters": {"a": {"c": 3}, "e": 5}},
      "model_errors": {"kinds": []},
      "sensor_sets": [{"name": "s", "sensors": [{"plugin": "p", "attach": "a", "sigma": 0.1,
                                                 "truth_parameters": {"sigma": 0.2}}]}],
      "filters": [{"plugin": "f"}]
    })");
    const auto e = mbobs::runner::parseExperiment(document, "/x/e.json");
    CHECK(e.truthModelParameters() == json::parse(R"({"a": {"b": 1, "c": 3}, "d": 4, "e": 5})"));
    CHECK(e.modelParameters == json::parse(R"({"a": {"b": 1, "c": 2}, "d": 4})"));
    CHECK(e.sensorSets[0].sensors[0].parameters == json::parse(R"({"attach": "a", "sigma": 0.1})"));
    CHECK(e.sensorSets[0].sensors[0].truthSideParameters() == json::parse(R"({"attach": "a", "sigma": 0.2})"));
    REQUIRE(e.modelErrors.size() == 1);
    CHECK(e.modelErrors[0].name == "none");
    const json resolved = e.toJson();
    CHECK(resolved["model"]["truth_parameters"] == document["model"]["truth_parameters"]);
    CHECK(resolved["sensor_sets"][0]["sensors"][0]["truth_parameters"] == json({{"sigma", 0.2}}));
    CHECK(mbobs::runner::parseExperiment(resolved, "/x/e.json").truthModelParameters() == e.truthModelParameters());
  }

  SECTION("a gravity difference written as truth_parameters equals the gravity model error") {
    Sandbox box;
    json asError = smallStudy();
    asError["repetitions"] = 1;
    asError["model_errors"] = {{"kinds", {"gravity"}}};
    json asTruth = asError;
    // gravity error: the filter's g is the truth's + 1 (-9.81 -> -8.81).
    asTruth["model"] = {{"plugin", "fourbar"},
                        {"parameters", {{"gravity_m_s2", -9.81 + 1.0}}},
                        {"truth_parameters", {{"gravity_m_s2", -9.81}}}};
    asTruth["model_errors"] = {{"kinds", json::array()}};
    box.write("error.json", asError);
    box.write("truth.json", asTruth);
    REQUIRE(box.run("run error.json --out a --jobs 1").exitCode == 0);
    const auto r = box.run("run truth.json --out b --jobs 1");
    INFO(r.err);
    REQUIRE(r.exitCode == 0);
    const json a = readJson(box.work / "a/results.json"), b = readJson(box.work / "b/results.json");
    REQUIRE(a["runs"].size() == b["runs"].size());
    for (std::size_t i = 0; i < a["runs"].size(); ++i) {
      CHECK(b["runs"][i]["model_error"] == "none");
      for (const char* figures : {"rmse", "uncorrected_rmse"})
        for (const char* q : {"position", "velocity", "acceleration"})
          CHECK(b["runs"][i][figures][q].get<double>() ==
                Approx(a["runs"][i][figures][q].get<double>()).epsilon(1e-9));
      CHECK(b["runs"][i]["uncorrected_rmse"]["position"].get<double>() > b["runs"][i]["rmse"]["position"].get<double>());
    }
    const json manifest = readJson(box.work / "b/manifest.json");
    CHECK(manifest["experiment"]["model"]["truth_parameters"]["gravity_m_s2"] == -9.81);
    CHECK(manifest["experiment"]["model"]["parameters"]["gravity_m_s2"] == -9.81 + 1.0);
  }

  SECTION("a truth-side sensor parameter changes the readings, not the filter's sensor model") {
    Sandbox box;
    json study = multirateStudy();
    study["sensor_sets"][0]["sensors"][1]["truth_parameters"] = {{"sigma", 0}};
    box.write("s.json", study);
    const auto r = box.run("record-log s.json --out log.csv");
    INFO(r.err);
    REQUIRE(r.exitCode == 0);
    const auto rows = lines(readFile(box.work / "log.csv"));
    const auto header = cells(rows.at(0));
    const auto column = [&](const std::string& name) {
      return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
    };
    const std::size_t encoder = column("encoder:crank/0"), theta = column("true/theta");
    REQUIRE(encoder < header.size());
    REQUIRE(theta < header.size());
    int readings = 0;
    for (std::size_t i = 1; i < rows.size(); ++i) {
      const auto row = cells(rows[i]);
      if (row[encoder].empty()) continue;
      ++readings;
      CHECK(row[encoder] == row[theta]);  // σ = 0 on the truth side: the exact angle
    }
    CHECK(readings == 20);  // every 10th of 200 steps
    // The filter still assumes the encoder's default σ: the manifest's filters see it.
    REQUIRE(box.run("run s.json --out out --jobs 1").exitCode == 0);
    CHECK(readJson(box.work / "out/manifest.json")["experiment"]["sensor_sets"][0]["sensors"][1]["truth_parameters"] ==
          json({{"sigma", 0}}));
  }

  SECTION("validation builds both models and both sensor sets") {
    Sandbox box;
    json study = multirateStudy();
    study["model"]["truth_parameters"] = {{"gravity_ms2", -9.81}};
    box.write("bad-model.json", study);
    checkOneLineError(box.run("validate bad-model.json"), {"bad-model.json", "/model/truth_parameters", "gravity_ms2"});
    study = multirateStudy();
    study["sensor_sets"][0]["sensors"][0]["truth_parameters"] = {{"sigma", -1}};
    box.write("bad-sensor.json", study);
    checkOneLineError(box.run("validate bad-sensor.json"),
                      {"bad-sensor.json", "/sensor_sets/0/sensors/0/truth_parameters", "sigma"});
    study = multirateStudy();
    study["model"]["truth_parameters"] = json::array();
    box.write("not-object.json", study);
    checkOneLineError(box.run("validate not-object.json"), {"/model/truth_parameters", "expected an object"});
  }
}

TEST_CASE("model outputs: RMSE of the filter and of the uncorrected model in results, CSV and report",
          "[runner][features]") {
  Sandbox box;
  json study = smallStudy();
  study["model"] = {{"plugin", "outputs-fourbar"}};
  study["repetitions"] = 1;
  box.write("outputs.json", study);
  const auto r = box.run(fixtures() + " run outputs.json --out out --jobs 2");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const json results = readJson(box.work / "out/results.json");
  REQUIRE(results["runs"].size() == 4);
  for (const auto& run : results["runs"]) {
    INFO(run.dump());
    REQUIRE(run.contains("outputs_rmse"));
    const json& outputs = run["outputs_rmse"];
    for (const char* name : {"crank_tip_x_m", "coupler_speed_m_s", "theta_rate_rad_s"}) {
      REQUIRE(outputs.contains(name));
      CHECK(outputs[name]["filter"].is_number());
      CHECK(outputs[name]["uncorrected"].is_number());
    }
    // θ̇ is the DOF's velocity: its output RMSE is the DOF velocity RMSE, over the same steps.
    CHECK(outputs["theta_rate_rad_s"]["filter"].get<double>() ==
          Approx(run["rmse"]["velocity_per_dof"][0].get<double>()).epsilon(1e-12));
    CHECK(outputs["theta_rate_rad_s"]["uncorrected"].get<double>() ==
          Approx(run["uncorrected_rmse"]["velocity_per_dof"][0].get<double>()).epsilon(1e-12));
    // The filters track: the estimate's outputs are closer to the truth than the uncorrected model's.
    CHECK(outputs["crank_tip_x_m"]["filter"].get<double>() < outputs["crank_tip_x_m"]["uncorrected"].get<double>());
  }
  const auto csv = lines(readFile(box.work / "out/results.csv"));
  CHECK(contains(csv.at(0), ",outputs_rmse_crank_tip_x_m_filter,outputs_rmse_until_divergence_crank_tip_x_m_filter,"
                 "outputs_rmse_crank_tip_x_m_uncorrected,"));
  CHECK(cells(csv.at(0)).size() == cells(csv.at(1)).size());
  const std::string report = readFile(box.work / "out/report.md");
  CHECK(contains(report, "Model outputs on gyro coupler"));
  CHECK(contains(report, "| filter | crank_tip_x_m | coupler_speed_m_s | theta_rate_rad_s |"));
  CHECK(contains(report, "Model outputs on encoder crank"));
  // A model without outputs: no outputs_rmse key, no table.
  json plain = smallStudy();
  plain["repetitions"] = 1;
  box.write("plain.json", plain);
  REQUIRE(box.run("run plain.json --out plain --jobs 1").exitCode == 0);
  CHECK_FALSE(readJson(box.work / "plain/results.json")["runs"][0].contains("outputs_rmse"));
  CHECK_FALSE(contains(readFile(box.work / "plain/report.md"), "Model outputs"));
  // merge reads outputs_rmse back
  REQUIRE(box.run(fixtures() + " run outputs.json --out s1 --shard 1/2 --jobs 1").exitCode == 0);
  REQUIRE(box.run(fixtures() + " run outputs.json --out s2 --shard 2/2 --jobs 1").exitCode == 0);
  REQUIRE(box.run("merge s1 s2 --out merged").exitCode == 0);
  CHECK(withoutTiming(readJson(box.work / "merged/results.json"))["runs"][0]["outputs_rmse"] ==
        results["runs"][0]["outputs_rmse"]);
}

TEST_CASE("report: horizontal position RMSE from the x and y DOFs", "[runner][features]") {
  const json document = json::parse(R"({
    "name": "ground", "dt": 0.01, "duration": 1, "model": {"plugin": "car"},
    "sensor_sets": [{"name": "gps", "sensors": [{"plugin": "gps", "attach": "chassis"}]}],
    "filters": [{"plugin": "errorEKF"}]
  })");
  const auto e = mbobs::runner::parseExperiment(document, "/x/e.json");
  mbobs::runner::RunResult run;
  run.done = true;
  run.dofNames = {"x", "y", "yaw"};
  mbobs::runner::DofFigures f;
  f.positionPerDof = {0.3, 0.4, 0.01};
  f.velocityPerDof = f.accelerationPerDof = {0, 0, 0};
  run.rmse = f;
  f.positionPerDof = {6.0, 8.0, 0.2};
  run.uncorrectedRmse = f;
  const std::string report = mbobs::runner::reportMarkdown(e, {run}, mbobs::runner::ReportContext{});
  CHECK(contains(report, "Horizontal position RMSE, sqrt(rmse_x² + rmse_y²), m"));
  CHECK(contains(report, "| errorEKF | 0.5 |"));
  CHECK(contains(report, "| *uncorrected model* | *10* |"));
  // Without x and y DOFs there is no such table.
  run.dofNames = {"theta", "y", "z"};
  CHECK_FALSE(contains(mbobs::runner::reportMarkdown(e, {run}, mbobs::runner::ReportContext{}), "Horizontal"));
}

TEST_CASE("gate_chi2: read, validated, passed to the filter", "[runner][features]") {
  Sandbox box;
  for (const json& bad : {json(-1), json(0), json("3"), json(true)}) {
    json study = multirateStudy();
    study["sensor_sets"][0]["sensors"][0]["gate_chi2"] = bad;
    box.write("bad.json", study);
    INFO(bad.dump());
    checkOneLineError(box.run("validate bad.json"), {"bad.json", "/sensor_sets/0/sensors/0/gate_chi2", "positive number"});
  }
  json study = multirateStudy();
  study["sensor_sets"][0]["sensors"][0]["gate_chi2"] = 9;
  const auto e = mbobs::runner::parseExperiment(study, "/x/e.json");
  CHECK(e.sensorSets[0].sensors[0].gateChi2 == 9.0);
  CHECK(e.sensorSets[0].sensors[1].gateChi2 == 0.0);
  CHECK_FALSE(e.sensorSets[0].sensors[0].parameters.contains("gate_chi2"));  // mbobs's key, not the plugin's
  CHECK(e.toJson()["sensor_sets"][0]["sensors"][0]["gate_chi2"] == 9.0);

  // A gate far below any fitting innovation rejects the gyroscope's readings, counted in
  // health.gated; without gates nothing is gated.
  study = multirateStudy();
  study["filters"] = json::parse(R"([{"plugin": "errorEKF"}])");
  box.write("ungated.json", study);
  study["sensor_sets"][0]["sensors"][0]["gate_chi2"] = 1e-12;
  box.write("gated.json", study);
  const auto ungated = box.run("run ungated.json --out ungated --jobs 1");
  const auto gated = box.run("run gated.json --out gated --jobs 1");
  INFO(gated.err);
  REQUIRE(ungated.exitCode == 0);
  REQUIRE(gated.exitCode == 0);
  const json a = readJson(box.work / "ungated/results.json")["runs"][0];
  const json b = readJson(box.work / "gated/results.json")["runs"][0];
  CHECK(a["health"]["gated"] == 0);
  CHECK(b["health"]["gated"].get<long>() > 100);  // of 200 gyroscope readings
  CHECK(b["rmse"]["position"] != a["rmse"]["position"]);
}

TEST_CASE("an override's std_scale: that filter's kappa there, the others' unchanged, --reference-tuning ignores it",
          "[runner][features]") {
  Sandbox box;
  json plain = smallStudy();
  plain["sensor_sets"].erase(1);
  plain["repetitions"] = 1;
  plain["duration"] = 0.5;
  box.write("plain.json", plain);
  json sensorKappa = plain;
  sensorKappa["sensor_sets"][0]["sensors"][0]["std_scale"] = 3;
  box.write("sensor.json", sensorKappa);
  json overridden = plain;
  overridden["filters"][0]["overrides"] =
      json::parse(R"([{"sensor_sets": ["gyro coupler"], "std_scale": {"gyroscope:coupler": 3}}])");
  box.write("override.json", overridden);
  for (const char* name : {"plain", "sensor", "override"})
    REQUIRE(box.run(std::string("run ") + name + ".json --out " + name + " --jobs 1").exitCode == 0);
  REQUIRE(box.run("run override.json --reference-tuning --out reference --jobs 1").exitCode == 0);
  const auto runs = [&](const char* folder) { return withoutTiming(readJson(box.work / folder / "results.json"))["runs"]; };
  const json a = runs("plain"), b = runs("sensor"), c = runs("override"), d = runs("reference");
  REQUIRE(c.size() == 2);
  CHECK(c[0]["filter"] == "errorEKF");
  CHECK(c[0]["rmse"] == b[0]["rmse"]);  // errorEKF: kappa 3, as if the sensor said so
  CHECK(c[0]["rmse"] != a[0]["rmse"]);
  CHECK(c[0]["tuning"] == "override");
  CHECK(c[1]["rmse"] == a[1]["rmse"]);  // DEKF keeps the sensor's kappa 1
  CHECK(d[0]["rmse"] == a[0]["rmse"]);
  CHECK(contains(readFile(box.work / "override/report.md"), "| gyro coupler | std_scale {\"gyroscope:coupler\":3.0} |"));
  // The resolved experiment in manifest.json carries it: merge reads the study back.
  REQUIRE(box.run("merge override --out merged").exitCode == 0);
  CHECK(readJson(box.work / "merged/manifest.json")["experiment"]["filters"][0]["overrides"][0]["std_scale"] ==
        json{{"gyroscope:coupler", 3.0}});
}

TEST_CASE("sensor labels and log columns", "[runner][features]") {
  const json document = json::parse(R"({
    "name": "labels", "dt": 0.01, "duration": 1, "model": {"plugin": "m"},
    "sensor_sets": [{"name": "s", "sensors": [
      {"plugin": "accelerometer", "attach": "crank"},
      {"plugin": "accelerometer", "attach": "crank", "position_m": [1, 0]},
      {"plugin": "gyroscope", "attach": "coupler"},
      {"plugin": "imu", "attach": "chassis", "label": "front imu", "log_columns": ["ax", "ay"]}]}],
    "filters": [{"plugin": "f"}]
  })");
  const auto e = mbobs::runner::parseExperiment(document, "/x/e.json");
  const auto& s = e.sensorSets[0].sensors;
  CHECK(s[0].label == "accelerometer0");
  CHECK(s[1].label == "accelerometer1");
  CHECK(s[2].label == "gyroscope:coupler");
  CHECK(s[3].label == "front imu");
  CHECK(s[3].logColumns == std::vector<std::string>{"ax", "ay"});
  CHECK_FALSE(s[3].parameters.contains("label"));
  json twice = document;
  twice["sensor_sets"][0]["sensors"][2]["label"] = "front imu";
  CHECK_THROWS_WITH(mbobs::runner::parseExperiment(twice, "/x/e.json"),
                    Catch::Contains("/sensor_sets/0/sensors/3/label") && Catch::Contains("no other sensor"));
  json comma = document;
  comma["sensor_sets"][0]["sensors"][3]["log_columns"] = {"a,b", "c"};
  CHECK_THROWS_WITH(mbobs::runner::parseExperiment(comma, "/x/e.json"),
                    Catch::Contains("/sensor_sets/0/sensors/3/log_columns/0"));
}

TEST_CASE("record-log then replay gives the simulated study's results bit for bit", "[runner][features][log]") {
  Sandbox box;
  SECTION("four-bar, errorEKF and DEKF, multirate encoder") {
    json study = multirateStudy();
    box.write("sim.json", study);
    REQUIRE(box.run("run sim.json --out sim --jobs 1").exitCode == 0);
    const auto recorded = box.run("record-log sim.json --out log.csv");
    INFO(recorded.err);
    REQUIRE(recorded.exitCode == 0);
    const auto rows = lines(readFile(box.work / "log.csv"));
    CHECK(rows.size() == 202);  // header, t = 0 and 200 steps
    CHECK(rows[0].rfind("t_s,gyroscope:coupler/0,encoder:crank/0,true/x1,true/x1/rate,true/x1/accel,", 0) == 0);
    study["log"] = {{"file", "log.csv"}, {"truth", true}};
    box.write("replay.json", study);
    const auto replay = box.run("run replay.json --out replay --jobs 2");
    INFO(replay.err);
    REQUIRE(replay.exitCode == 0);
    const json a = readJson(box.work / "sim/results.json"), b = readJson(box.work / "replay/results.json");
    CHECK(accuracy(a) == accuracy(b));
    CHECK(b["runs"][0]["rmse"]["position"].get<double>() > 0.0);
    CHECK(b["runs"][1]["rmse"]["position"].get<double>() > 0.0);
    CHECK(contains(readFile(box.work / "replay/report.md"), "Readings replayed from the log"));

    SECTION("without truth: no RMSE, the cost and the estimates still") {
      study["log"]["truth"] = false;
      study["output"]["history_csv"] = true;
      box.write("blind.json", study);
      const auto blind = box.run("run blind.json --out blind --jobs 1");
      INFO(blind.err);
      REQUIRE(blind.exitCode == 0);
      const json c = readJson(box.work / "blind/results.json");
      for (std::size_t i = 0; i < c["runs"].size(); ++i) {
        const json& run = c["runs"][i];
        CHECK(run["status"] == "ok");
        CHECK(run["rmse"].is_null());
        CHECK(run["uncorrected_rmse"].is_null());
        CHECK(run["consistency"]["nees_mean"].is_null());
        CHECK(run["cost"]["us_per_step"].is_number());
        CHECK(run["consistency"]["nis_mean"] == a["runs"][i]["consistency"]["nis_mean"]);  // same readings
        CHECK(run["health"] == a["runs"][i]["health"]);
        REQUIRE(run["files"]["history"].is_string());
        CHECK(lines(readFile(box.work / "blind" / run["files"]["history"].get<std::string>())).size() == 202);
      }
      // The report says why there is no accuracy, instead of tables of dashes that would read as
      // "the filter does not run on that set", and does not claim the filters track.
      const std::string report = readFile(box.work / "blind/report.md");
      CHECK(contains(report, "No RMSE tables: the replayed log has no truth columns"));
      CHECK_FALSE(contains(report, "Position RMSE of the DOFs"));
      CHECK_FALSE(contains(report, "tracks the mechanism"));
      CHECK(contains(report, "cannot be judged here"));
    }
  }

  SECTION("pendulum chain, errorEKF") {
    json study = json::parse(R"({
      "name": "chain", "model": {"plugin": "pendulum-chain", "parameters": {"links": 3}},
      "model_errors": {"kinds": ["initial_position"], "scale": 0.5},
      "sensor_sets": [{"name": "gyros", "sensors": [
        {"plugin": "gyroscope", "attach": "link1"},
        {"plugin": "gyroscope", "attach": "link3", "period_s": 0.02, "log_columns": ["gyro tip"]}]}],
      "filters": [{"plugin": "errorEKF"}],
      "dt": 0.005, "duration": 0.5, "seed": 11, "timing_repetitions": 1, "output": {"plots": false}
    })");
    box.write("sim.json", study);
    REQUIRE(box.run("run sim.json --out sim --jobs 1").exitCode == 0);
    REQUIRE(box.run("record-log sim.json --out chain.csv").exitCode == 0);
    CHECK(contains(lines(readFile(box.work / "chain.csv")).at(0), "t_s,gyroscope:link1/0,gyro tip,true/"));
    study["log"] = {{"file", "chain.csv"}, {"truth", true}};
    box.write("replay.json", study);
    const auto replay = box.run("run replay.json --out replay --jobs 1");
    INFO(replay.err);
    REQUIRE(replay.exitCode == 0);
    CHECK(accuracy(readJson(box.work / "sim/results.json")) == accuracy(readJson(box.work / "replay/results.json")));
  }
}

TEST_CASE("record-log writes the model's inputs after the time, at every row", "[runner][features][log]") {
  Sandbox box;
  json study = smallStudy();
  study["repetitions"] = 1;
  study["model"] = {{"plugin", "outputs-fourbar"}, {"parameters", {{"input_names", {"torque_Nm", "valve_rad"}}}}};
  box.write("inputs.json", study);
  const auto r = box.run(fixtures() + " record-log inputs.json --out log.csv");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const auto rows = lines(readFile(box.work / "log.csv"));
  REQUIRE(rows.size() > 3);
  CHECK(rows[0].rfind("t_s,torque_Nm,valve_rad,", 0) == 0);
  CHECK(contains(rows[0], ",true/theta"));
  // Input i at t is (i + 1)·t in the fixture: the cells read back exactly.
  for (std::size_t i = 1; i < rows.size(); ++i) {
    INFO(rows[i]);
    std::stringstream row(rows[i]);
    std::string t, torque, valve;
    std::getline(row, t, ',');
    std::getline(row, torque, ',');
    std::getline(row, valve, ',');
    CHECK(std::stod(torque) == std::stod(t));
    CHECK(std::stod(valve) == 2.0 * std::stod(t));
  }
  // A model input named like another column of the log is refused.
  study["model"]["parameters"]["input_names"] = {"t_s"};
  box.write("clash.json", study);
  checkOneLineError(box.run(fixtures() + " record-log clash.json --out clash.csv"),
                    {"model 'fourbar'", "input name \"t_s\" cannot be a log column", "no other column"});
}

TEST_CASE("record-log refuses what it cannot write", "[runner][features][log]") {
  Sandbox box;
  json study = multirateStudy();
  study["repetitions"] = 2;
  box.write("s.json", study);
  checkOneLineError(box.run("record-log s.json --out a.csv --sensor-set nope"), {"--sensor-set", "gyro+encoder"});
  checkOneLineError(box.run("record-log s.json --out a.csv --repetition 2"), {"--repetition", "0 to 1"});
  REQUIRE(box.run("record-log s.json --out a.csv --repetition 1").exitCode == 0);
  checkOneLineError(box.run("record-log s.json --out a.csv"), {"a.csv"});  // exists, no --force
  REQUIRE(box.run("record-log s.json --out a.csv --force").exitCode == 0);
}

TEST_CASE("a bad log is refused before anything runs: exit 2, one line naming the file and line",
          "[runner][features][log]") {
  Sandbox box;
  json study = multirateStudy();
  box.write("sim.json", study);
  REQUIRE(box.run("record-log sim.json --out good.csv").exitCode == 0);
  const auto rows = lines(readFile(box.work / "good.csv"));
  const auto header = cells(rows[0]);
  const auto write = [&](const std::string& name, std::vector<std::string> text) {
    std::string out;
    for (const auto& line : text) out += line + "\n";
    box.writeText(name, out);
    json replay = study;
    replay["log"] = {{"file", name}, {"truth", true}};
    box.write("replay-" + name + ".json", replay);
    return "replay-" + name + ".json";
  };
  const auto edited = [&](std::size_t row, std::size_t column, const std::string& value) {
    auto copy = rows;
    auto c = cells(copy[row]);
    c[column] = value;
    copy[row] = joined(c);
    return copy;
  };
  const auto refused = [&](const std::string& file, const std::vector<std::string>& parts) {
    checkOneLineError(box.run("validate " + file), parts);
    const auto r = box.run("run " + file + " --out never");
    checkOneLineError(r, parts);
    CHECK_FALSE(fs::exists(box.work / "never"));
  };

  SECTION("missing column") {
    auto copy = rows;
    for (auto& line : copy) {
      auto c = cells(line);
      c.erase(c.begin() + 2);  // encoder:crank/0
      line = joined(c);
    }
    refused(write("missing.csv", copy), {"missing.csv", ":1", "encoder:crank/0"});
  }
  SECTION("missing truth column when truth scores the run") {
    auto copy = rows;
    const auto at = static_cast<std::size_t>(std::find(header.begin(), header.end(), "true/theta/rate") - header.begin());
    for (auto& line : copy) {
      auto c = cells(line);
      c.erase(c.begin() + static_cast<long>(at));
      line = joined(c);
    }
    refused(write("notruth.csv", copy), {"notruth.csv", "true/theta/rate"});
  }
  SECTION("non-numeric cell") {
    refused(write("text.csv", edited(7, 1, "abc")), {"text.csv:8:2", "gyroscope:coupler/0", "abc"});
  }
  SECTION("NaN cell") {
    refused(write("nan.csv", edited(5, 1, "nan")), {"nan.csv:6:2", "gyroscope:coupler/0"});
  }
  SECTION("time not on the experiment's grid") {
    refused(write("grid.csv", edited(10, 0, "0.04625")), {"grid.csv:11:1", "t_s", "grid", "0.04625"});
  }
  SECTION("shorter than the experiment") {
    auto copy = rows;
    copy.resize(150);
    refused(write("short.csv", copy), {"short.csv", "ends at t = 0.74 s", "line 150", "expected rows up to t = 1"});
  }
  SECTION("a step without a row, with truth") {
    auto copy = rows;
    copy.erase(copy.begin() + 40);
    refused(write("gap.csv", copy), {"gap.csv", "no row at t = 0.195", "step 39"});
  }
  SECTION("a missing file") {
    json replay = study;
    replay["log"] = {{"file", "absent.csv"}, {"truth", false}};
    box.write("absent.json", replay);
    refused("absent.json", {"absent.csv"});
  }
  SECTION("log_columns of the wrong length") {
    json replay = study;
    replay["sensor_sets"][0]["sensors"][0]["log_columns"] = {"a", "b"};
    replay["log"] = {{"file", "good.csv"}, {"truth", false}};
    box.write("columns.json", replay);
    refused("columns.json", {"/sensor_sets/0/sensors/0/log_columns", "expected 1 column name"});
  }
}

TEST_CASE("the shipped log replays to the simulated study it was recorded from", "[runner][features][log]") {
  Sandbox box;
  const std::string configs = sourceDir() + "/configs";
  const auto sim = box.run("run '" + configs + "/replay-fourbar-simulated.json' --out sim --jobs 1");
  INFO(sim.err);
  REQUIRE(sim.exitCode == 0);
  const auto replay = box.run("run '" + configs + "/replay-fourbar.json' --out replay --jobs 1");
  INFO(replay.err);
  REQUIRE(replay.exitCode == 0);
  CHECK(accuracy(readJson(box.work / "sim/results.json")) == accuracy(readJson(box.work / "replay/results.json")));
}

TEST_CASE("the shipped vehicle log, inputs included, replays to the simulated vehicle study it was recorded from",
          "[runner][features][log][vehicle]") {
  // 2 s of the car-park loop, wheel Hall sensors and GPS, errorEKF; the truth of every coordinate
  // is in the log, so the model outputs are scored too.
  Sandbox box;
  const std::string configs = sourceDir() + "/configs";
  const auto sim = box.run("run '" + configs + "/vehicle-replay-simulated.json' --out sim --jobs 1");
  INFO(sim.err);
  REQUIRE(sim.exitCode == 0);
  const auto replay = box.run("run '" + configs + "/vehicle-replay.json' --out replay --jobs 1");
  INFO(replay.err);
  REQUIRE(replay.exitCode == 0);
  const auto a = readJson(box.work / "sim/results.json");
  const auto b = readJson(box.work / "replay/results.json");
  // The replay's vehicle takes its inputs from the log (its maneuver names it): the inputs at
  // every step, exactly the maneuver's values there. Not bit for bit: between two rows the
  // steering rate is the log's slope, and at a step on a row of the 20 ms maneuver (every 5th)
  // the simulated study may take the slope of the other side of that row (the tie is broken by
  // the last bit of t). Measured: 1.2e-11 relative on the position RMSE, at most 8.5e-5 on any
  // figure (the uncorrected model's yaw rate).
  const json replayConfig = readJson(configs + "/vehicle-replay.json");
  CHECK(replayConfig["model"]["parameters"]["maneuver"] == replayConfig["log"]["file"]);
  CHECK(lines(readFile(configs + "/logs/vehicle-carpark-2s.csv")).at(0).rfind(
            "t_s,steering_rad,drive_torque_Nm,brake_pressure_Pa,wheel_encoder:", 0) == 0);
  checkClose(accuracy(a), accuracy(b), 1e-3);
  const double position = a["runs"][0]["rmse"]["position"].get<double>();
  CHECK(std::abs(b["runs"][0]["rmse"]["position"].get<double>() - position) < 1e-9 * position);
  REQUIRE(a["runs"][0].contains("outputs_rmse"));
  checkClose(a["runs"][0]["outputs_rmse"], b["runs"][0]["outputs_rmse"], 1e-3);
  // The observer follows the GPS: far closer to the truth than the uncorrected model.
  CHECK(a["runs"][0]["rmse"]["position"].get<double>() < a["runs"][0]["uncorrected_rmse"]["position"].get<double>() / 2);
}

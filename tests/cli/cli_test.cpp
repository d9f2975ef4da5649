// The mbobs program as a user runs it: each case runs build/bin/mbobs (MBOBS_BUILD_DIR) in
// a fresh temporary folder and checks its exit code, its output and the files it leaves.
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string program() {
  if (const char* build = std::getenv("MBOBS_BUILD_DIR")) {
    const fs::path candidate = fs::path(build) / "bin" / "mbobs";
    if (fs::exists(candidate)) return candidate.string();
  }
  return MBOBS_TEST_PROGRAM;
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

fs::path makeTemporaryFolder() {
  std::string pattern = (fs::temp_directory_path() / "mbobs-cli-test-XXXXXX").string();
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  REQUIRE(::mkdtemp(buffer.data()) != nullptr);
  return buffer.data();
}

struct Result {
  int exitCode = -1;
  std::string out, err;
};

/// A temporary working folder for the program, and another for its captured output (so
/// that the working folder holds only what the program wrote).
struct Sandbox {
  fs::path work = makeTemporaryFolder();
  fs::path capture = makeTemporaryFolder();
  ~Sandbox() {
    std::error_code ec;
    fs::remove_all(work, ec);
    fs::remove_all(capture, ec);
  }

  /// Runs `mbobs <arguments>` (a shell word list) in `work`.
  Result run(const std::string& arguments) const {
    const std::string command = "cd '" + work.string() + "' && '" + program() + "' " +
                                arguments + " >'" + (capture / "out").string() + "' 2>'" +
                                (capture / "err").string() + "'";
    const int status = std::system(command.c_str());
    INFO("mbobs " << arguments);
    REQUIRE(status != -1);
    REQUIRE_FALSE(WIFSIGNALED(status));  // never dies by a signal
    REQUIRE(WIFEXITED(status));
    Result r;
    r.exitCode = WEXITSTATUS(status);
    r.out = readFile(capture / "out");
    r.err = readFile(capture / "err");
    return r;
  }

  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(work))
      names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
};

/// One line on stderr, starting "mbobs: error: ", containing `part`.
void checkOneLineError(const Result& r, const std::string& part) {
  INFO("stderr: " << r.err);
  const auto errLines = lines(r.err);
  REQUIRE(errLines.size() == 1);
  CHECK(errLines[0].rfind("mbobs: error: ", 0) == 0);
  CHECK(contains(errLines[0], part));
}

const std::string kFourBarHeader =
    "t,q0,q1,q2,q3,q4,qp0,qp1,qp2,qp3,qp4,qpp0,qpp1,qpp2,qpp3,qpp4";

}  // namespace

TEST_CASE("simulate writes the trajectory CSV and prints its figures", "[cli]") {
  Sandbox box;
  const auto r = box.run("simulate fourbar --duration 10 --dt 0.005 --formulation ali3p --out traj.csv");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  CHECK(r.err.empty());
  CHECK(contains(r.out, "traj.csv"));
  CHECK(contains(r.out, "2000 steps"));
  CHECK(contains(r.out, "max constraint residual"));
  CHECK(contains(r.out, "max velocity residual"));
  CHECK(contains(r.out, "relative energy drift"));
  CHECK(contains(r.out, "non-converged steps"));

  const auto csv = lines(readFile(box.work / "traj.csv"));
  REQUIRE(csv.size() == 2002);  // header + 2001 rows, t = 0 ... 10 s
  CHECK(csv[0] == kFourBarHeader);
  CHECK(csv[1].rfind("0,", 0) == 0);
  CHECK(std::count(csv[1].begin(), csv[1].end(), ',') == 15);
  CHECK(std::stod(csv[2].substr(0, csv[2].find(','))) == Approx(0.005));
  CHECK(std::stod(csv.back().substr(0, csv.back().find(','))) == Approx(10.0));
  // The first row is the consistent initial state (the toolbox's mbeMechModelFourBars1): x1 = 1, y1
  // = √3.
  std::istringstream first(csv[1]);
  std::string cell;
  std::vector<double> values;
  while (std::getline(first, cell, ',')) values.push_back(std::stod(cell));
  REQUIRE(values.size() == 16);
  CHECK(values[1] == Approx(1.0).margin(1e-12));
  CHECK(values[2] == Approx(1.7320508075688772).margin(1e-12));
  // Nothing but the named file is left behind (no temporary file).
  CHECK(box.files() == std::vector<std::string>{"traj.csv"});
}

TEST_CASE("simulate with --formulation matrixr", "[cli]") {
  Sandbox box;
  const auto r = box.run("simulate fourbar --formulation matrixr --out r.csv");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const auto csv = lines(readFile(box.work / "r.csv"));
  REQUIRE(csv.size() == 2002);
  CHECK(csv[0] == kFourBarHeader);
}

TEST_CASE("simulate writes <model>-<formulation>.csv by default and never replaces it",
          "[cli]") {
  Sandbox box;
  REQUIRE(box.run("simulate fourbar --duration 0.1").exitCode == 0);
  REQUIRE(box.files() == std::vector<std::string>{"fourbar-ali3p.csv"});
  CHECK(lines(readFile(box.work / "fourbar-ali3p.csv")).size() == 22);

  // An existing file at the default path stays as it was.
  std::ofstream(box.work / "fourbar-ali3p.csv") << "precious\n";
  const auto refused = box.run("simulate fourbar --duration 0.1");
  CHECK(refused.exitCode != 0);
  checkOneLineError(refused, "fourbar-ali3p.csv");
  CHECK(contains(refused.err, "--force"));
  CHECK(readFile(box.work / "fourbar-ali3p.csv") == "precious\n");
  CHECK(box.files() == std::vector<std::string>{"fourbar-ali3p.csv"});

  // With --force it is replaced.
  const auto forced = box.run("simulate fourbar --duration 0.1 --force");
  CHECK(forced.exitCode == 0);
  CHECK(lines(readFile(box.work / "fourbar-ali3p.csv")).size() == 22);
}

TEST_CASE("an unknown model is bad input, named in one line", "[cli]") {
  Sandbox box;
  const auto r = box.run("simulate nosuchmodel");
  CHECK(r.exitCode == 2);
  checkOneLineError(r, "'nosuchmodel'");
  CHECK(contains(r.err, "fourbar"));  // lists what is available
  CHECK(box.files().empty());
}

TEST_CASE("bad option values are bad input, named in one line", "[cli]") {
  Sandbox box;
  struct Case {
    const char* arguments;
    const char* named;
  };
  for (const Case c : {Case{"simulate fourbar --dt -0.005", "--dt"},
                       Case{"simulate fourbar --dt 0", "--dt"},
                       Case{"simulate fourbar --dt abc", "--dt"},
                       Case{"simulate fourbar --duration 0", "--duration"},
                       Case{"simulate fourbar --duration -3", "--duration"},
                       Case{"simulate fourbar --formulation bogus", "bogus"},
                       Case{"simulate fourbar --params missing.json", "missing.json"},
                       Case{"simulate fourbar --no-such-option", "--no-such-option"},
                       Case{"simulate", "MODEL"},
                       Case{"frobnicate", "frobnicate"},
                       Case{"frobnicate --help", "frobnicate"},
                       Case{"--plugins /nonexistent/folder plugins", "/nonexistent/folder"}}) {
    INFO(c.arguments);
    const auto r = box.run(c.arguments);
    CHECK(r.exitCode == 2);
    checkOneLineError(r, c.named);
  }
  CHECK(box.files().empty());
}

TEST_CASE("model parameters from --params reach the model and are checked", "[cli]") {
  Sandbox box;
  std::ofstream(box.work / "light.json") << R"({"gravity_m_s2": -1.62})";
  const auto ok = box.run("simulate fourbar --duration 0.1 --params light.json --out moon.csv");
  INFO(ok.err);
  CHECK(ok.exitCode == 0);

  std::ofstream(box.work / "typo.json") << R"({"gravity": -1.62})";
  const auto typo = box.run("simulate fourbar --duration 0.1 --params typo.json --out x.csv");
  CHECK(typo.exitCode == 2);
  checkOneLineError(typo, "gravity");
  CHECK(contains(typo.err, "fourbar"));

  std::ofstream(box.work / "broken.json") << "{\"gravity_m_s2\": }";
  const auto broken = box.run("simulate fourbar --params broken.json --out x.csv");
  CHECK(broken.exitCode == 2);
  checkOneLineError(broken, "broken.json");
  CHECK(contains(broken.err, "line 1"));
  CHECK_FALSE(fs::exists(box.work / "x.csv"));
}

TEST_CASE("a parameter file nested too deep or with a number beyond a double is bad input", "[cli]") {
  Sandbox box;
  // Deep enough to overflow the stack in a recursive dump or copy of the document if accepted.
  std::ofstream(box.work / "deep.json") << "{\"gravity_m_s2\": " << std::string(100000, '[')
                                        << std::string(100000, ']') << "}";
  std::ofstream(box.work / "huge.json") << "{\n  \"gravity_m_s2\": -1e999\n}";
  for (const char* option : {"--params", "--model-params", "--filter-params"}) {
    for (const char* file : {"deep.json", "huge.json"}) {
      const std::string command = std::string(option) == "--params"
                                      ? "simulate fourbar --duration 0.1 --out x.csv --params " + std::string(file)
                                      : "estimate fourbar --filter errorEKF --sensors gyroscope:coupler --duration 0.1 " +
                                            std::string(option) + " " + file;
      INFO(command);
      const auto r = box.run(command);
      CHECK(r.exitCode == 2);
      checkOneLineError(r, std::string(option) + ": " + file + ": not valid JSON: ");
      CHECK(contains(r.err, std::string(file) == "deep.json"
                                ? "at line 1, column 273: expected arrays and objects nested at most 256 deep"
                                : "at line 2, column 19: expected a finite number, got -1e999 (a number beyond the "
                                  "range of a double)"));
    }
  }
  CHECK(box.files() == std::vector<std::string>{"deep.json", "huge.json"});
}

TEST_CASE("a sensor spec that is not UTF-8 is bad input", "[cli]") {
  Sandbox box;
  const auto r = box.run("estimate fourbar --filter errorEKF --duration 0.1 --sensors \"$(printf 'gyroscope:coupler:sigma=\\377')\"");
  CHECK(r.exitCode == 2);
  checkOneLineError(r, "sensor spec \"gyroscope:coupler:sigma=\\xff\": expected UTF-8 text, got the byte "
                       "\"\\xff\" at byte 25 (not valid UTF-8)");
  CHECK(box.files().empty());
}

TEST_CASE("an unwritable output path is bad input and leaves nothing", "[cli]") {
  Sandbox box;
  const auto r = box.run("simulate fourbar --out /nonexistent/x.csv");
  CHECK(r.exitCode == 2);
  checkOneLineError(r, "/nonexistent/x.csv");

  fs::create_directory(box.work / "folder");
  const auto folder = box.run("simulate fourbar --out folder");
  CHECK(folder.exitCode == 2);
  checkOneLineError(folder, "folder");
  CHECK(box.files() == std::vector<std::string>{"folder"});
  CHECK(fs::is_empty(box.work / "folder"));
}

TEST_CASE("the --help output explains every option and exits 0", "[cli]") {
  Sandbox box;
  const auto main = box.run("--help");
  CHECK(main.exitCode == 0);
  for (const char* word : {"simulate", "plugins", "--plugins", "MBOBS_PLUGIN_PATH", "Exit codes"})
    CHECK(contains(main.out, word));

  const auto simulate = box.run("simulate --help");
  CHECK(simulate.exitCode == 0);
  for (const char* word : {"MODEL", "--duration", "--dt", "--formulation", "ali3p", "matrixr",
                           "matrixr-euler", "lagrange-baumgarte", "--params", "--out", "--force",
                           "seconds"})
    CHECK(contains(simulate.out, word));

  CHECK(box.run("plugins --help").exitCode == 0);
  CHECK(box.run("--version").exitCode == 0);
}

TEST_CASE("mbobs with no arguments prints the help, option and command typos get a did-you-mean", "[cli]") {
  Sandbox box;
  const auto bare = box.run("");
  CHECK(bare.exitCode == 0);
  for (const char* word : {"simulate", "plugins", "schema", "--plugins", "Exit codes"}) CHECK(contains(bare.out, word));
  const auto option = box.run("simulate fourbar --duratoin 1");
  CHECK(option.exitCode == 2);
  checkOneLineError(option, "unexpected arguments '--duratoin', '1'; did you mean '--duration'?");
  const auto command = box.run("simulat fourbar");
  CHECK(command.exitCode == 2);
  checkOneLineError(command, "unknown command 'simulat'; did you mean 'simulate'?");
  CHECK(box.files().empty());
}

TEST_CASE("plugins --describe prints every parameter with unit, default per model, range and meaning", "[cli]") {
  Sandbox box;
  const auto filter = box.run("plugins --describe errorEKF");
  INFO(filter.err);
  REQUIRE(filter.exitCode == 0);
  const auto rows = lines(filter.out);
  CHECK(contains(rows.at(0), "filter errorEKF 1.0.0: Indirect error-state EKF"));
  const auto row = [&](const std::string& key) {
    for (const auto& line : rows)
      if (line.rfind(key + " ", 0) == 0) return line;
    FAIL("no row for " << key);
    return std::string();
  };
  CHECK(contains(filter.out, "KEY"));
  CHECK(contains(filter.out, "MEANING"));
  // The shipped tuning table's defaults, per model where they differ.
  CHECK(contains(row("transition_noise_zpp"), "[z]^2/s^3"));
  CHECK(contains(row("transition_noise_zpp"), "fourbar 0.0916297857297023"));
  CHECK(contains(row("transition_noise_zpp"), "fivebar 0.549778714378"));
  CHECK(contains(row("transition_noise_zpp"), "other models 3.0461741978670"));
  CHECK(contains(row("update"), "\"batch\""));
  CHECK(contains(row("update"), "one of \"batch\" \"sequential\""));
  CHECK(contains(row("penalty"), "1000000000.0"));
  CHECK(contains(row("penalty"), "a number > 0"));
  CHECK(contains(row("sensitivity_refresh_steps"), "an integer ≥ 1"));

  const auto model = box.run("plugins --describe fourbar");
  REQUIRE(model.exitCode == 0);
  CHECK(contains(model.out, "model fourbar"));
  for (const char* part : {"bar_lengths_m", "[2.0, 8.0, 5.0]", "gravity_m_s2", "m/s^2", "-9.81"})
    CHECK(contains(model.out, part));

  const auto unknown = box.run("plugins --describe errorEFK");
  CHECK(unknown.exitCode == 2);
  checkOneLineError(unknown, "no plugin named 'errorEFK'; did you mean 'errorEKF'?");
}

TEST_CASE("schema writes the JSON Schema of experiments with every plugin's parameters", "[cli]") {
  Sandbox box;
  const auto r = box.run("schema --out schema.json");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  std::ifstream in(box.work / "schema.json");
  const auto schema = nlohmann::json::parse(in);
  CHECK(schema["$schema"] == "http://json-schema.org/draft-07/schema#");
  CHECK(schema["required"].size() == 6);
  const auto& ekf = schema["definitions"]["filter"]["errorEKF"];
  CHECK(ekf["additionalProperties"] == false);
  CHECK(ekf["properties"]["update"]["enum"] == nlohmann::json::array({"batch", "sequential"}));
  CHECK(ekf["properties"]["penalty"]["exclusiveMinimum"] == 0);
  CHECK(schema["definitions"]["model"]["vehicle"]["properties"]["chassis_mass_kg"]["default"] == 450.0);
  CHECK(schema["definitions"]["sensor"]["gyroscope"]["properties"].contains("attach"));
  // Standard output without --out.
  CHECK(nlohmann::json::parse(box.run("schema").out) == schema);
}

TEST_CASE("plugins lists the model plugins of the build tree", "[cli]") {
  Sandbox box;
  const auto r = box.run("plugins");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const auto out = lines(r.out);
  REQUIRE_FALSE(out.empty());
  CHECK(contains(out[0], "KIND"));
  CHECK(contains(out[0], "NAME"));
  CHECK(contains(out[0], "VERSION"));
  CHECK(contains(out[0], "DESCRIPTION"));
  CHECK(contains(out[0], "FILE"));
  CHECK(std::any_of(out.begin(), out.end(), [](const std::string& line) {
    return line.rfind("model", 0) == 0 && contains(line, " fourbar ") &&
           contains(line, "libmbobs_fourbar.so");
  }));
  CHECK(contains(r.out, "searched"));
  // The test fixtures live in a folder that discovery does not search.
  CHECK_FALSE(contains(r.out, "fixture"));
}

TEST_CASE("the --plugins option takes one folder per use, before or after the command", "[cli]") {
  Sandbox box;
  fs::create_directory(box.work / "extra");
  fs::create_directory(box.work / "more");
  const auto before = box.run("--plugins extra --plugins more simulate fourbar --duration 0.1 --out a.csv");
  INFO(before.err);
  CHECK(before.exitCode == 0);
  const auto listing = box.run("plugins --plugins extra --plugins more");
  INFO(listing.err);
  REQUIRE(listing.exitCode == 0);
  const auto extra = listing.out.find((box.work / "extra").string());
  const auto more = listing.out.find((box.work / "more").string());
  REQUIRE(extra != std::string::npos);
  REQUIRE(more != std::string::npos);
  CHECK(extra < more);  // searched in the order given
}

TEST_CASE("estimate prints the figures of a run that tracks, and flags one that diverged", "[cli]") {
  Sandbox box;
  const auto ok = box.run("estimate fourbar --sensors gyroscope:coupler --duration 1 --out ok.csv");
  INFO(ok.err);
  REQUIRE(ok.exitCode == 0);
  CHECK(contains(ok.out, "status       ok"));
  CHECK(contains(ok.out, "RMSE of the DOFs (mean over DOFs"));
  CHECK_FALSE(contains(ok.out, "DIVERGED"));
  CHECK(fs::exists(box.work / "ok.csv"));

  // CEKF's explicit-Euler Riccati step overshoots with the crank gyroscope's small sigma at the
  // demo tuning (it fails in the toolbox's demo under GNU Octave too): the errors of its first
  // steps must not read as a result.
  const auto bad = box.run("estimate fourbar --filter CEKF --sensors gyroscope:crank --duration 1 --out bad.csv");
  INFO(bad.out << bad.err);
  CHECK(bad.exitCode == 1);
  CHECK(contains(bad.out, "where the filter DIVERGED (not a result"));
  CHECK(contains(bad.out, "status       diverged at step"));
}

namespace {
std::string sourceDir() {
  const char* source = std::getenv("MBOBS_SOURCE_DIR");
  return source ? source : ".";
}

// Every number under "rmse" and "uncorrected_rmse" of every run of results.json, in order,
// and each run's status ("ok", "diverged", ...) as a number's stand-in: 0 for ok, 1 otherwise.
std::vector<double> rmseFigures(const fs::path& results) {
  const auto j = nlohmann::json::parse(readFile(results));
  std::vector<double> out;
  std::function<void(const nlohmann::json&)> collect = [&](const nlohmann::json& v) {
    if (v.is_number()) out.push_back(v.get<double>());
    else if (v.is_array() || v.is_object())
      for (const auto& item : v) collect(item);
  };
  for (const auto& run : j.at("runs")) {
    out.push_back(run.at("status").get<std::string>() == "ok" ? 0.0 : 1.0);
    collect(run.at("rmse"));
    collect(run.at("uncorrected_rmse"));
  }
  return out;
}
}  // namespace

TEST_CASE("simulate runs a mechanism file through the planar plugin", "[cli][planar]") {
  Sandbox box;
  std::ofstream(box.work / "p.json") << R"({"mechanism": ")" << sourceDir()
                                      << R"(/configs/mechanisms/slider-crank.json"})";
  const auto ok = box.run("simulate planar --duration 0.5 --params p.json --out sc.csv");
  INFO(ok.err);
  CHECK(ok.exitCode == 0);
  CHECK(contains(ok.out, "non-converged steps                0"));

  std::ofstream(box.work / "bad.json") << R"({"points": [{"name": "A", "fixed_m": [0, 0]}, {"name": "1", "guess_m": [1, 0]}],
    "bodies": [{"name": "bar", "points": ["A", "1"], "mass_kg": 1, "uniform_bar": true}],
    "coordinates": [{"name": "theta", "type": "angle", "points": ["A", "1"]}], "independent": ["tehta"]})";
  std::ofstream(box.work / "q.json") << R"({"mechanism": "bad.json"})";
  const auto bad = box.run("simulate planar --params q.json --out x.csv");
  CHECK(bad.exitCode == 2);
  checkOneLineError(bad, "bad.json: /independent/0: unknown coordinate 'tehta'");
  CHECK_FALSE(fs::exists(box.work / "x.csv"));
}

// The comparison studies with their model entry replaced by the mechanism file give the
// shipped models' RMSE figures (both variants without plots and with one timing pass, which
// change no RMSE but a third of the run time).
TEST_CASE("the comparison studies on fourbar.json and fivebar.json give the shipped models' RMSE", "[cli][planar]") {
  for (const std::string mechanism : {"fourbar", "fivebar"}) {
    INFO("comparison-" << mechanism);
    Sandbox box;
    auto experiment = nlohmann::json::parse(readFile(sourceDir() + "/configs/comparison-" + mechanism + ".json"));
    experiment["timing_repetitions"] = 1;
    experiment["repetitions"] = 1;  // the model terms are the same in every noise realisation
    experiment["output"] = {{"plots", false}, {"history_csv", false}};
    // CEKF_TR and BatchMRF cost milliseconds a step (most of this test under the sanitizers) and
    // evaluate no model term that CEKF and DEKF, which they build on, do not.
    auto& filters = experiment["filters"];
    for (auto f = filters.begin(); f != filters.end();)
      f = (*f)["plugin"] == "CEKF_TR" || (*f)["plugin"] == "BatchMRF" ? filters.erase(f) : f + 1;
    std::ofstream(box.work / "shipped.json") << experiment.dump();
    experiment["model"] = {{"plugin", "planar"},
                           {"parameters", {{"mechanism", sourceDir() + "/configs/mechanisms/" + mechanism + ".json"}}}};
    std::ofstream(box.work / "file.json") << experiment.dump();
    for (const char* variant : {"shipped", "file"}) {
      const auto r = box.run(std::string("run ") + variant + ".json --out " + variant);
      INFO(variant << ": " << r.err);
      REQUIRE(r.exitCode == 0);
    }
    const auto a = rmseFigures(box.work / "shipped" / "results.json");
    const auto b = rmseFigures(box.work / "file" / "results.json");
    REQUIRE(a.size() == b.size());
    REQUIRE(a.size() > 100);
    double worst = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (a[k] != b[k]) worst = std::max(worst, std::abs(a[k] - b[k]) / std::abs(a[k]));
    CHECK(worst <= 1e-9);
    WARN("comparison-" << mechanism << ": " << a.size() << " RMSE figures, largest relative difference " << worst);
  }
}

TEST_CASE("configs/rodarray1dof.json: every filter tracks the double parallelogram on the rod encoder", "[cli][planar]") {
  Sandbox box;
  auto experiment = nlohmann::json::parse(readFile(sourceDir() + "/configs/rodarray1dof.json"));
  experiment["model"]["parameters"]["mechanism"] = sourceDir() + "/configs/mechanisms/rodarray1dof.json";
  experiment["duration"] = 4;
  experiment["repetitions"] = 1;
  experiment["sensor_sets"].erase(1);  // the toolbox's x1 encoder: see the experiment's note
  for (auto& f : experiment["filters"]) f.erase("sensor_sets");
  std::ofstream(box.work / "rod.json") << experiment.dump();
  const auto r = box.run("run rod.json --out rod");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const auto results = nlohmann::json::parse(readFile(box.work / "rod" / "results.json"));
  REQUIRE(results["runs"].size() == experiment["filters"].size());
  for (const auto& run : results["runs"]) {
    INFO(run["filter"].get<std::string>());
    CHECK(run["status"] == "ok");
    CHECK(run["rmse"]["position"].get<double>() < 0.1 * run["uncorrected_rmse"]["position"].get<double>());
    // DEKFprojections sees the model through independent rows: its D P Dᵀ stays positive
    // definite (with the redundant row its Cholesky failed in 332 steps of 400).
    if (run["filter"] == "DEKFprojections") CHECK(run["health"]["not_positive_definite"] == 0);
  }
}

TEST_CASE("configs/track-sideslip.json: errorEKF on the 14-DOF car follows the measured sideslip of the real drive",
          "[cli][vehicle]") {
  // The shipped real-car study on its first 40 s (inside the development segment), errorEKF only:
  // the estimate must follow the log's measured sideslip and yaw rate and beat the same model
  // left uncorrected (measured: 0.355° and 0.0029 rad/s against 0.448° and 0.032 rad/s).
  Sandbox box;
  std::string text = readFile(sourceDir() + "/configs/track-sideslip.json");
  for (std::size_t at = text.find("${experiment_dir}"); at != std::string::npos; at = text.find("${experiment_dir}", at))
    text.replace(at, std::string("${experiment_dir}").size(), sourceDir() + "/configs");
  auto experiment = nlohmann::json::parse(text);
  experiment["duration"] = 40;
  experiment["output"] = {{"plots", false}, {"history_csv", false}};
  experiment["filters"] = nlohmann::json::array({experiment["filters"][0]});
  REQUIRE(experiment["filters"][0]["plugin"] == "errorEKF");
  std::ofstream(box.work / "track.json") << experiment.dump();
  const auto r = box.run("run track.json --out track --parallel-timing");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const auto results = nlohmann::json::parse(readFile(box.work / "track" / "results.json"));
  REQUIRE(results["runs"].size() == 1);
  const auto& run = results["runs"][0];
  REQUIRE(run["status"] == "ok");
  const auto& sideslip = run["outputs_rmse"]["sideslip_rad"];
  const auto& yawRate = run["outputs_rmse"]["yaw_rate_rad_s"];
  WARN("track drive, first 40 s: sideslip RMSE " << sideslip << " rad, yaw rate " << yawRate << " rad/s");
  CHECK(sideslip["filter"].get<double>() < 0.45 / 57.29577951308232);
  CHECK(sideslip["filter"].get<double>() < 0.9 * sideslip["uncorrected"].get<double>());
  CHECK(yawRate["filter"].get<double>() < 0.01);
  CHECK(yawRate["filter"].get<double>() < 0.2 * yawRate["uncorrected"].get<double>());
}

TEST_CASE("an output path that is a device, a FIFO or a symbolic link is never replaced", "[cli]") {
  Sandbox box;
  REQUIRE(::mkfifo((box.work / "fifo").c_str(), 0644) == 0);
  std::ofstream(box.work / "real.csv") << "mine\n";
  fs::create_symlink("real.csv", box.work / "link.csv");
  struct Case {
    const char* arguments;
    const char* message;
  };
  for (const Case c : {Case{"simulate fourbar --duration 0.1 --out fifo", "cannot write 'fifo': it is a FIFO, not a regular file"},
                       Case{"simulate fourbar --duration 0.1 --out link.csv",
                            "cannot write 'link.csv': it is a symbolic link, not a regular file"},
                       Case{"estimate fourbar --sensors gyroscope:coupler --duration 0.1 --out fifo", "it is a FIFO"}}) {
    INFO(c.arguments);
    const auto r = box.run(c.arguments);
    CHECK(r.exitCode == 2);
    checkOneLineError(r, c.message);
  }
  CHECK(fs::is_fifo(fs::symlink_status(box.work / "fifo")));
  CHECK(fs::is_symlink(fs::symlink_status(box.work / "link.csv")));
  CHECK(readFile(box.work / "real.csv") == "mine\n");
  CHECK(box.files() == std::vector<std::string>{"fifo", "link.csv", "real.csv"});
  // A device node (root only can make one): never replaced either.
  if (::mknod((box.work / "null").c_str(), S_IFCHR | 0666, ::makedev(1, 3)) == 0) {
    const auto r = box.run("simulate fourbar --duration 0.1 --out null");
    CHECK(r.exitCode == 2);
    checkOneLineError(r, "cannot write 'null': it is a character device, not a regular file");
    CHECK(fs::is_character_file(fs::symlink_status(box.work / "null")));
  }
}

TEST_CASE("a parameter file that is a device, a FIFO or a folder is refused at once", "[cli]") {
  Sandbox box;
  REQUIRE(::mkfifo((box.work / "fifo").c_str(), 0644) == 0);
  fs::create_directory(box.work / "folder");
  struct Case {
    const char* arguments;
    const char* message;
  };
  for (const Case c : {Case{"simulate fourbar --params /dev/zero", "--params: /dev/zero: cannot read: it is not a regular file (a character device)"},
                       Case{"simulate fourbar --params /dev/urandom", "/dev/urandom: cannot read: it is not a regular file"},
                       Case{"simulate fourbar --params fifo", "--params: fifo: cannot read: it is not a regular file (a FIFO)"},
                       Case{"simulate fourbar --params folder", "--params: folder: cannot read: it is a folder, not a file"},
                       Case{"validate /dev/zero", "/dev/zero: cannot read: it is not a regular file (a character device)"},
                       Case{"validate folder", "folder: cannot read: it is a folder, not a file"}}) {
    INFO(c.arguments);
    const auto r = box.run(c.arguments);
    CHECK(r.exitCode == 2);
    checkOneLineError(r, c.message);
  }
}

TEST_CASE("estimate: timing repetitions beyond 1000 and seeds outside 0 to 2^64 - 1 are refused", "[cli]") {
  Sandbox box;
  const std::string estimate = "estimate fourbar --sensors gyroscope:coupler --duration 0.05 ";
  struct Case {
    std::string arguments;
    const char* message;
  };
  for (const Case& c : {Case{estimate + "--timing-repetitions 2000000000",
                             "--timing-repetitions: expected an integer from 1 to 1000, got 2000000000"},
                        Case{estimate + "--timing-repetitions 0", "--timing-repetitions: expected an integer from 1 to 1000"},
                        Case{estimate + "--seed -1", "--seed: expected a non-negative integer (below 2^64), got '-1'"},
                        Case{estimate + "--seed 18446744073709551616",
                             "--seed: expected a non-negative integer (below 2^64), got '18446744073709551616'"},
                        Case{estimate + "--seed 1e3", "--seed: expected a non-negative integer (below 2^64), got '1e3'"},
                        Case{estimate + "--seed +5", "--seed: expected a non-negative integer (below 2^64), got '+5'"}}) {
    INFO(c.arguments);
    const auto r = box.run(c.arguments);
    CHECK(r.exitCode == 2);
    checkOneLineError(r, c.message);
  }
  CHECK(box.files().empty());
  const auto largest = box.run(estimate + "--seed 18446744073709551615 --out e.csv");
  INFO(largest.err);
  CHECK(largest.exitCode == 0);
  CHECK(contains(largest.out, "seed 18446744073709551615,"));
}

TEST_CASE("an empty option value is refused, not read as the option left out", "[cli]") {
  Sandbox box;
  std::ofstream(box.work / "x.json") << "{}";
  for (const std::string arguments :
       {"run x.json --out ''", "run x.json --shard ''", "simulate fourbar --out ''", "simulate fourbar --params ''",
        "estimate fourbar --sensors gyroscope:coupler --out ''", "estimate fourbar --sensors '' --duration 0.1",
        "merge x --out ''", "record-log x.json --out ''", "record-log x.json --out l.csv --sensor-set ''",
        "validate ''"}) {
    INFO(arguments);
    const auto r = box.run(arguments);
    CHECK(r.exitCode == 2);
    checkOneLineError(r, "expected a non-empty value, got ''");
  }
  CHECK(box.files() == std::vector<std::string>{"x.json"});
}

TEST_CASE("a failed write on standard output is an error, exit code 2", "[cli]") {
  Sandbox box;
  const std::string command = "cd '" + box.work.string() + "' && '" + program() + "' plugins >/dev/full 2>'" +
                              (box.capture / "err").string() + "'";
  const int status = std::system(command.c_str());
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 2);
  Result r;
  r.err = readFile(box.capture / "err");
  checkOneLineError(r, "writing to standard output failed: No space left on device");
}

TEST_CASE("a signal during simulate or estimate leaves no temporary file", "[cli]") {
  for (const int signal : {SIGINT, SIGTERM, SIGHUP}) {
    Sandbox box;
    INFO("signal " << signal);
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      if (::chdir(box.work.c_str()) != 0) ::_exit(127);
      if (std::freopen((box.capture / "err").c_str(), "w", stderr) == nullptr) ::_exit(127);
      if (std::freopen((box.capture / "out").c_str(), "w", stdout) == nullptr) ::_exit(127);
      const std::string path = program();
      ::execl(path.c_str(), path.c_str(), "simulate", "fourbar", "--duration", "1000", "--dt", "0.001", "--out",
              "t.csv", static_cast<char*>(nullptr));
      ::_exit(127);
    }
    // Wait for the temporary file, then the signal.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (box.files().empty() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    REQUIRE(box.files().size() == 1);
    CHECK(box.files().front().rfind(".t.csv.tmp-", 0) == 0);
    ::kill(pid, signal);
    int status = 0;
    ::waitpid(pid, &status, 0);
    INFO(readFile(box.capture / "err"));
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 128 + signal);
    CHECK(box.files().empty());
  }
}

TEST_CASE("the batch estimator runs from the command line and refuses a malformed option", "[cli]") {
  Sandbox box;
  const auto ok = box.run("estimate fourbar --filter BatchMRF --sensors gyroscope:coupler --duration 0.2");
  INFO(ok.err);
  CHECK(ok.exitCode == 0);
  std::ofstream(box.work / "bad.json") << R"({"sigma_position": -1})";
  const auto bad = box.run("estimate fourbar --filter BatchMRF --sensors gyroscope:coupler --duration 0.2 "
                           "--filter-params bad.json --out bad.csv");
  CHECK(bad.exitCode == 2);
  checkOneLineError(bad, "sigma_position");
  std::ofstream(box.work / "noise.json") << R"({"transition_noise_zpp": 0.5})";
  const auto noise = box.run("estimate fourbar --filter BatchMRF --sensors gyroscope:coupler --duration 0.2 "
                             "--filter-params noise.json --out noise.csv");
  CHECK(noise.exitCode == 2);
  checkOneLineError(noise, "transition_noise_zpp");
  CHECK_FALSE(fs::exists(box.work / "bad.csv"));
  CHECK_FALSE(fs::exists(box.work / "noise.csv"));
}

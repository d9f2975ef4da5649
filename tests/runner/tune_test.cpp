// mbobs tune: the search finds a known optimum (the measurement sigma of the generator, by the
// NIS objective), gives the same bits at any --jobs, scores a log on its truth, refuses bad
// options with one line naming the option, and stops on Ctrl-C with the best so far.
#include <catch2/catch.hpp>

#include <cmath>
#include <csignal>

#include <sys/wait.h>

#include "runner/support.hpp"

using namespace runner_test;
using json = nlohmann::json;

namespace {

/// DEKF on the four-bar with its model exact and the crank angle read by an encoder (a reading
/// linear in the filter's state): the filter is told sigma 0.01, the readings carry 0.02, and
/// the plant noise is small, so the NIS is consistent at std_scale 2 and only there.
json knownSigmaStudy() {
  return json::parse(R"({
    "name": "known sigma",
    "model": {"plugin": "fourbar"},
    "model_errors": {"kinds": []},
    "sensor_sets": [{"name": "encoder crank", "sensors": [
      {"plugin": "encoder", "attach": "crank", "sigma": 0.01, "truth_parameters": {"sigma": 0.02}}]}],
    "filters": [{"plugin": "DEKF", "parameters": {"transition_noise_zpp": 1e-4, "init_var_z": 1e-6, "init_var_zp": 1e-6}},
                {"plugin": "CEKF"}],
    "dt": 0.005, "duration": 2, "repetitions": 3, "seed": 3,
    "output": {"plots": false}
  })");
}

const char* kTuneSigma =
    "tune known.json --filter DEKF --sensor-set 'encoder crank' --params std_scale:encoder:crank --objective nis "
    "--budget 30 --held-out 3";

}  // namespace

TEST_CASE("tune finds the generator's measurement sigma by the NIS objective, within 10 %", "[runner][tune]") {
  Sandbox box;
  box.write("known.json", knownSigmaStudy());
  const auto r = box.run(std::string(kTuneSigma) + " --out out --jobs 2");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const json tuned = readJson(box.work / "out/tuned.json");
  const double kappa = tuned["sensors"]["encoder:crank"]["std_scale"].get<double>();
  CHECK(kappa > 1.8);
  CHECK(kappa < 2.2);
  // The override carries the kappa too, for DEKF alone: pasted into the study (whose seeds are
  // the tuning seeds), DEKF's runs score the tuned objective again, mean |ln(NIS / channels)|.
  CHECK(tuned["override"]["std_scale"]["encoder:crank"].get<double>() == kappa);
  json pasted = knownSigmaStudy();
  pasted["filters"][0]["overrides"] = json::array({tuned["override"]});
  box.write("pasted.json", pasted);
  REQUIRE(box.run("run pasted.json --out pasted --jobs 1").exitCode == 0);
  double sum = 0.0;
  int dekfRuns = 0;
  const json pastedResults = readJson(box.work / "pasted/results.json");
  for (const auto& run : pastedResults["runs"]) {
    if (run["filter"] != "DEKF") continue;
    CHECK(run["tuning"] == "override");
    sum += std::abs(std::log(run["consistency"]["nis_mean"].get<double>() /
                             run["consistency"]["nis_channels"].get<double>()));
    ++dekfRuns;
  }
  REQUIRE(dekfRuns == 3);
  CHECK(sum / dekfRuns == Approx(tuned["objective"]["after"].get<double>()).epsilon(1e-12));
  CHECK(tuned["complete"] == true);
  CHECK(tuned["evaluations"].get<int>() <= 30);
  CHECK(tuned["objective"]["name"] == "nis");
  // At the start (kappa 1) the NIS is about 4 times its expected value: |ln 4| = 1.39.
  CHECK(tuned["objective"]["before"].get<double>() > 1.0);
  CHECK(tuned["objective"]["after"].get<double>() < 0.2);
  CHECK(tuned["objective"]["held_out_after"].get<double>() < tuned["objective"]["held_out_before"].get<double>());
  CHECK(tuned["seeds"]["tuning"].size() == 3);
  CHECK(tuned["seeds"]["held_out"].size() == 3);
  for (const auto& held : tuned["seeds"]["held_out"])
    for (const auto& seen : tuned["seeds"]["tuning"]) CHECK(held["seed"] != seen["seed"]);
  const std::string report = readFile(box.work / "out/report.md");
  CHECK(contains(report, "| tuned |"));
  CHECK(contains(report, "held-out seeds"));
  CHECK(readJson(box.work / "out/manifest.json")["tune"]["objective"] == "nis");
  CHECK(box.files() == std::vector<std::string>{"known.json", "out", "pasted", "pasted.json"});
}

TEST_CASE("tune writes the same tuned.json bits at --jobs 1 and 2", "[runner][tune]") {
  Sandbox box;
  json study = smallStudy();
  box.write("small.json", study);
  const std::string tune = "tune small.json --filter DEKF --sensor-set 'gyro coupler' --budget 14 --held-out 2 ";
  REQUIRE(box.run(tune + "--jobs 1 --out one").exitCode == 0);
  REQUIRE(box.run(tune + "--jobs 2 --out two").exitCode == 0);
  const std::string one = readFile(box.work / "one/tuned.json");
  CHECK(one == readFile(box.work / "two/tuned.json"));
  CHECK(readFile(box.work / "one/convergence.dat") == readFile(box.work / "two/convergence.dat"));
  const json tuned = json::parse(one);
  CHECK(tuned["evaluations"] == 14);
  CHECK(tuned["searched"].size() == 4);  // DEKF's noise keys
  CHECK(tuned["override"]["sensor_sets"] == json::array({"gyro coupler"}));
  CHECK(tuned["objective"]["after"].get<double>() <= tuned["objective"]["before"].get<double>());
  // Another search seed searches other points.
  REQUIRE(box.run(tune + "--jobs 2 --seed 2 --out three").exitCode == 0);
  CHECK(readFile(box.work / "three/convergence.dat") != readFile(box.work / "one/convergence.dat"));
}

TEST_CASE("tune scores a recorded log on its truth, with no held-out seeds", "[runner][tune]") {
  Sandbox box;
  const auto r = box.run("tune '" + sourceDir() + "/configs/replay-fourbar.json' --filter DEKF --sensor-set "
                         "'gyro coupler + slow encoder crank' --params transition_noise_zpp --budget 6 --out out");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const json tuned = readJson(box.work / "out/tuned.json");
  CHECK(tuned["objective"]["runs"]["before"]["runs"] == 1);
  CHECK(tuned["objective"]["held_out_after"].is_null());
  CHECK(std::isfinite(tuned["objective"]["before"].get<double>()));
  CHECK(contains(readFile(box.work / "out/report.md"), "A recorded log is one realisation"));

  // The same log without its truth: the RMSE cannot be scored.
  json noTruth = readJson(sourceDir() + "/configs/replay-fourbar.json");
  noTruth["log"] = {{"file", sourceDir() + "/configs/logs/fourbar-multirate.csv"}, {"truth", false}};
  box.write("no-truth.json", noTruth);
  checkOneLineError(box.run("tune no-truth.json --filter DEKF --sensor-set 'gyro coupler + slow encoder crank' --out x"),
                    {"--objective rmse: needs the truth of the DOFs", "use nis"});
  CHECK(!fs::exists(box.work / "x"));
}

TEST_CASE("tune refuses bad options with one line naming the option, and writes nothing", "[runner][tune]") {
  Sandbox box;
  box.write("known.json", knownSigmaStudy());
  const std::string tune = "tune known.json --filter DEKF --sensor-set 'encoder crank' --out out ";
  checkOneLineError(box.run(tune + "--params init_var_q"),
                    {"--params: 'init_var_q' is not a tunable parameter of filter 'DEKF'", "did you mean 'init_var_z'"});
  checkOneLineError(box.run(tune + "--params std_scale:gyroscope:crank"),
                    {"std_scale:gyroscope:crank: expected a sensor of set 'encoder crank' (encoder:crank)"});
  checkOneLineError(box.run(tune + "--bounds init_var_z=1e-3:1e-3"), {"--bounds: init_var_z: expected LO < HI"});
  checkOneLineError(box.run(tune + "--bounds init_var_z=0:1"), {"--bounds: init_var_z: expected bounds > 0"});
  checkOneLineError(box.run(tune + "--bounds init_var_z=-1:1"), {"--bounds: init_var_z: expected bounds > 0"});
  checkOneLineError(box.run(tune + "--params init_var_z --bounds init_var_zp=1:2"),
                    {"--bounds: 'init_var_zp' is not a searched parameter (searched: init_var_z)"});
  checkOneLineError(box.run(tune + "--bounds init_var_z"), {"--bounds: expected KEY=LO:HI"});
  checkOneLineError(box.run(tune + "--budget 0"), {"--budget: expected a number of evaluations from 1", "got 0"});
  checkOneLineError(box.run(tune + "--objective rmse:1,2"), {"--objective: expected rmse, rmse:WP,WV,WA"});
  checkOneLineError(box.run(tune + "--objective output:sideslip_rad"),
                    {"--objective output:sideslip_rad: expected an output of the filter's model (none)"});
  checkOneLineError(box.run("tune known.json --filter EKF --sensor-set 'encoder crank' --out out"),
                    {"--filter: expected the name of a filter of known.json (DEKF, CEKF), got 'EKF'"});
  checkOneLineError(box.run("tune known.json --filter DEKF --sensor-set gyro --out out"),
                    {"--sensor-set: expected a sensor set that filter 'DEKF' runs on (encoder crank), got 'gyro'"});
  // CEKF computes no NIS: found at the first evaluation, before the search.
  checkOneLineError(box.run("tune known.json --filter CEKF --sensor-set 'encoder crank' --objective nis --budget 5 --out out"),
                    {"--objective nis: the filter reports no NIS"});
  CHECK(box.files() == std::vector<std::string>{"known.json"});
  // The output folder follows run's rules.
  fs::create_directory(box.work / "taken");
  box.writeText("taken/mine.txt", "not results");
  checkOneLineError(box.run("tune known.json --filter DEKF --sensor-set 'encoder crank' --budget 2 --out taken"),
                    {"'taken' exists already"});
  CHECK(readFile(box.work / "taken/mine.txt") == "not results");
}

TEST_CASE("Ctrl-C stops tune, writes the best so far marked incomplete, exits 130", "[runner][tune]") {
  Sandbox box;
  box.write("known.json", knownSigmaStudy());
  const int status = interruptWhen(box, {"tune", "known.json", "--filter", "DEKF", "--sensor-set", "encoder crank",
                                         "--budget", "100000", "--jobs", "1", "--out", "out"},
                                   " 5/100000 evaluations", 30, SIGINT);
  INFO(readFile(box.capture / "err"));
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  const json tuned = readJson(box.work / "out/tuned.json");
  CHECK(tuned["complete"] == false);
  CHECK(tuned["evaluations"].get<int>() >= 5);
  CHECK(tuned["evaluations"].get<int>() < 100000);
  CHECK(tuned["objective"]["held_out_after"].is_null());
  CHECK(tuned["parameters"].is_object());
  CHECK(contains(readFile(box.work / "out/report.md"), "INCOMPLETE"));
  CHECK(readJson(box.work / "out/manifest.json")["complete"] == false);
  CHECK(box.files() == std::vector<std::string>{"known.json", "out"});
}

TEST_CASE("tune counts a diverged run as a failure, never as a good score", "[runner][tune]") {
  Sandbox box;
  // SCKF with the reference's plant noise diverges on the five-bar coupler gyros in every seed
  // (configs/comparison-fivebar.json, 'SCKF (reference tuning)'); its RMSE before diverging is small.
  json study = readJson(sourceDir() + "/configs/comparison-fivebar.json");
  study["repetitions"] = 1;
  study["output"]["plots"] = false;
  box.write("fivebar.json", study);
  const auto r = box.run("tune fivebar.json --filter 'SCKF (reference tuning)' --sensor-set 'gyros couplers' "
                         "--budget 1 --held-out 0 --out out");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const json tuned = readJson(box.work / "out/tuned.json");
  CHECK(tuned["objective"]["runs"]["before"]["failed"] == 1);
  CHECK(tuned["objective"]["runs"]["before"]["per_run"][0].is_null());
  CHECK(tuned["objective"]["before"].get<double>() >= 1e6);
  CHECK(contains(readFile(box.work / "out/report.md"), "(1 of 1 runs failed)"));
}

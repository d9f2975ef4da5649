// `mbobs run`, `mbobs merge`, `mbobs validate` on small studies, as a user runs them: the
// results.json contract, independence from --jobs, sharding, reproducibility, data safety,
// divergence and interruption.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include <catch2/catch.hpp>

#include "support.hpp"

using namespace runner_test;
using nlohmann::json;

namespace {

std::vector<std::string> csvLines(const fs::path& path) {
  std::vector<std::string> lines;
  std::istringstream in(readFile(path));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

void checkFigures(const json& figures, std::size_t dofs) {
  REQUIRE(figures.is_object());
  for (const char* q : {"position", "velocity", "acceleration"}) {
    INFO(q);
    REQUIRE(figures.contains(q));
    CHECK(figures[q].is_number());
    const std::string perDof = std::string(q) + "_per_dof";
    REQUIRE(figures.contains(perDof));
    REQUIRE(figures[perDof].is_array());
    CHECK(figures[perDof].size() == dofs);
    double mean = 0.0;
    for (const auto& v : figures[perDof]) mean += v.get<double>();
    CHECK(figures[q].get<double>() == Approx(mean / static_cast<double>(dofs)));
  }
}

}  // namespace

TEST_CASE("run writes the results.json contract, results.csv, report.md, plots and manifest.json",
          "[runner]") {
  Sandbox box;
  json study = smallStudy();
  study["output"]["plots"] = true;
  study["output"]["history_csv"] = true;
  box.write("small.json", study);
  const auto r = box.run("run small.json --out out --jobs 2");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  CHECK(contains(r.out, "out/report.md"));
  CHECK(box.files() == std::vector<std::string>{"out", "small.json"});  // no staging folder left

  const json results = readJson(box.work / "out/results.json");
  CHECK(results["experiment"] == "small");
  CHECK(results["complete"] == true);
  CHECK(results["shard"].is_null());
  REQUIRE(results["runs"].size() == 8);  // 2 sets × 2 filters × 2 repetitions
  std::set<std::string> seen;
  for (std::size_t i = 0; i < results["runs"].size(); ++i) {
    const json& run = results["runs"][i];
    INFO(run.dump());
    for (const char* key : {"model", "sensor_set", "filter", "model_error", "repetition", "seed", "dt", "steps", "rmse",
                            "uncorrected_rmse", "cost", "consistency", "health", "status", "message"})
      REQUIRE(run.contains(key));
    CHECK(run["index"] == i);
    CHECK(run["model"] == "fourbar");
    CHECK(run["model_error"] == "gravity+initial_position");
    CHECK(run["dt"] == 0.005);
    CHECK(run["steps"] == 200);
    CHECK(run["status"] == "ok");
    CHECK(run["message"] == "");
    CHECK(run["seed"].is_number_unsigned());
    checkFigures(run["rmse"], 1);
    checkFigures(run["uncorrected_rmse"], 1);
    CHECK(run["rmse"]["position"].get<double>() < run["uncorrected_rmse"]["position"].get<double>());
    CHECK(run["cost"]["us_per_step"].get<double>() > 0.0);
    CHECK(run["cost"]["real_time_factor"].get<double>() > 0.0);
    CHECK(run["cost"]["concurrent"] == false);
    CHECK(run["consistency"]["nees_mean"].is_number());
    // errorEKF and DEKF form S = H P Hᵀ + R: NIS is a positive number over one channel per step.
    REQUIRE(run["consistency"]["nis_mean"].is_number());
    CHECK(run["consistency"]["nis_mean"].get<double>() > 0.0);
    CHECK(run["consistency"]["nis_channels"].get<double>() == 1.0);
    for (const char* key : {"updates", "skipped_non_finite", "not_positive_definite", "non_converged_iterations", "gated"})
      CHECK(run["health"][key].is_number_integer());
    CHECK(run["health"]["updates"].get<long>() > 0);
    seen.insert(run["sensor_set"].get<std::string>() + "/" + run["filter"].get<std::string>() + "/" +
                std::to_string(run["repetition"].get<int>()));
    const std::string history = run["files"]["history"];
    CHECK(fs::exists(box.work / "out" / history));
    if (run["repetition"] == 0) {
      REQUIRE(run["files"]["plot"].is_string());
      CHECK(fs::file_size(box.work / "out" / run["files"]["plot"].get<std::string>()) > 1000);
    } else {
      CHECK(run["files"]["plot"].is_null());
    }
  }
  CHECK(seen.size() == 8);
  // The same repetition has the same seed for every filter and sensor set.
  for (const auto& run : results["runs"])
    CHECK(run["seed"] == results["runs"][run["repetition"].get<int>()]["seed"]);
  CHECK(results["runs"][0]["seed"] != results["runs"][1]["seed"]);

  const auto csv = csvLines(box.work / "out/results.csv");
  REQUIRE(csv.size() == 9);
  CHECK(csv[0].rfind("index,model,sensor_set,filter,", 0) == 0);
  CHECK(contains(csv[0], "rmse_position_theta"));
  CHECK(contains(csv[0], "us_per_step"));
  CHECK(contains(csv[1], "gyro coupler"));

  const std::string report = readFile(box.work / "out/report.md");
  for (const char* part : {"# small", "Position RMSE", "Velocity RMSE", "Acceleration RMSE", "µs per filter step",
                           "| filter | gyro coupler | encoder crank |", "*uncorrected model*", "| errorEKF |",
                           "| DEKF |", "## Reading", "most accurate", "sequentially", "Mean NIS",
                           "accuracy-vs-cost.png"})
    CHECK(contains(report, part));
  CHECK(fs::file_size(box.work / "out/plots/accuracy-vs-cost.png") > 1000);

  const json manifest = readJson(box.work / "out/manifest.json");
  for (const char* key : {"experiment", "seeds", "git", "build", "host", "plugins", "filters_resolved", "execution"})
    CHECK(manifest.contains(key));
  CHECK(manifest["git"]["commit"].is_string());
  CHECK(manifest["build"]["compiler"].get<std::string>().rfind("g++", 0) == 0);
  CHECK(manifest["host"]["cpu"].is_string());
  CHECK(manifest["execution"]["jobs"] == 2);
  CHECK(manifest["execution"]["timing"] == "sequential");
  std::set<std::string> plugins;
  for (const auto& p : manifest["plugins"]) {
    plugins.insert(p["name"].get<std::string>());
    CHECK(p["version"].is_string());
    CHECK(fs::exists(p["file"].get<std::string>()));
  }
  CHECK(plugins == std::set<std::string>{"fourbar", "gyroscope", "encoder", "errorEKF", "DEKF"});
  CHECK(manifest["filters_resolved"].size() == 4);
  CHECK(manifest["seeds"]["repetitions"][1]["seed"] == results["runs"][1]["seed"]);
  // The resolved experiment is a valid experiment file itself.
  box.write("resolved.json", manifest["experiment"]);
  CHECK(box.run("validate resolved.json").exitCode == 0);
}

TEST_CASE("results.json is the same with one job and with two, apart from timing", "[runner]") {
  Sandbox box;
  box.write("small.json", smallStudy());
  REQUIRE(box.run("run small.json --out one --jobs 1").exitCode == 0);
  REQUIRE(box.run("run small.json --out two --jobs 2").exitCode == 0);
  const json one = readJson(box.work / "one/results.json");
  const json two = readJson(box.work / "two/results.json");
  CHECK(withoutTiming(one) == withoutTiming(two));
  CHECK(one["runs"][0]["cost"]["us_per_step"] != nullptr);
  CHECK(two["runs"][0]["cost"]["us_per_step"] != nullptr);
  CHECK(readJson(box.work / "one/manifest.json")["execution"]["timing"] == "sequential");
  // --parallel-timing changes only the cost figures too, and says so.
  REQUIRE(box.run("run small.json --out par --jobs 2 --parallel-timing").exitCode == 0);
  const json par = readJson(box.work / "par/results.json");
  CHECK(withoutTiming(par) == withoutTiming(one));
  CHECK(par["runs"][0]["cost"]["concurrent"] == true);
  CHECK(contains(readFile(box.work / "par/report.md"), "Timed in parallel"));
}

TEST_CASE("three shards merged equal the unsharded study", "[runner]") {
  Sandbox box;
  box.write("small.json", smallStudy());
  REQUIRE(box.run("run small.json --out whole --jobs 2").exitCode == 0);
  for (int k = 1; k <= 3; ++k) {
    const auto r = box.run("run small.json --shard " + std::to_string(k) + "/3 --out shard" + std::to_string(k));
    INFO(r.err);
    REQUIRE(r.exitCode == 0);
    const json part = readJson(box.work / ("shard" + std::to_string(k)) / "results.json");
    CHECK(part["shard"]["index"] == k);
    CHECK(part["shard"]["count"] == 3);
    for (const auto& run : part["runs"]) CHECK(run["index"].get<int>() % 3 == k - 1);
    CHECK(contains(readFile(box.work / ("shard" + std::to_string(k)) / "report.md"), "Shard " + std::to_string(k) + "/3"));
  }
  // Given in any order.
  const auto merged = box.run("merge shard3 shard1 shard2 --out merged");
  INFO(merged.err);
  REQUIRE(merged.exitCode == 0);
  CHECK(withoutTiming(readJson(box.work / "merged/results.json")) == withoutTiming(readJson(box.work / "whole/results.json")));
  CHECK(readFile(box.work / "merged/results.csv").size() > 0);
  const json manifest = readJson(box.work / "merged/manifest.json");
  CHECK(manifest["merged_from"].size() == 3);
  CHECK(manifest["shard"].is_null());
  CHECK(contains(readFile(box.work / "merged/report.md"), "Merged from 3 shards"));

  // A missing shard, a shard given twice, a foreign one: refused, nothing written.
  checkOneLineError(box.run("merge shard1 shard2 --out bad"), {"3/3", "missing"});
  checkOneLineError(box.run("merge shard1 shard1 shard2 shard3 --out bad"), {"shard1", "both shard 1/3"});
  json other = smallStudy();
  other["seed"] = 8;
  box.write("other.json", other);
  REQUIRE(box.run("run other.json --shard 3/3 --out foreign").exitCode == 0);
  checkOneLineError(box.run("merge shard1 shard2 foreign --out bad"), {"foreign", "not a shard of the same experiment"});
  checkOneLineError(box.run("merge shard1 shard2 shard3 --out merged"), {"merged", "--force"});
  CHECK_FALSE(fs::exists(box.work / "bad"));
}

TEST_CASE("the same seed reproduces bit-identical results, another seed other noise", "[runner]") {
  Sandbox box;
  box.write("small.json", smallStudy());
  REQUIRE(box.run("run small.json --out a").exitCode == 0);
  REQUIRE(box.run("run small.json --out b").exitCode == 0);
  const json a = readJson(box.work / "a/results.json");
  CHECK(withoutTiming(a) == withoutTiming(readJson(box.work / "b/results.json")));
  CHECK(readFile(box.work / "a/results.csv").substr(0, 40) == readFile(box.work / "b/results.csv").substr(0, 40));

  json other = smallStudy();
  other["seed"] = 8;
  box.write("other.json", other);
  REQUIRE(box.run("run other.json --out c").exitCode == 0);
  const json c = readJson(box.work / "c/results.json");
  CHECK(c["runs"][0]["seed"] != a["runs"][0]["seed"]);
  CHECK(c["runs"][0]["rmse"]["position"] != a["runs"][0]["rmse"]["position"]);

  // A run's seed reproduces it with `mbobs estimate` (same protocol, same noise).
  const json& run = a["runs"][0];  // gyro coupler, errorEKF, repetition 0
  const auto estimate = box.run("estimate fourbar --filter errorEKF --sensors gyroscope:coupler --duration 1 --seed " +
                                std::to_string(run["seed"].get<std::uint64_t>()) + " --out e.csv");
  REQUIRE(estimate.exitCode == 0);
  char expected[64];
  std::snprintf(expected, sizeof expected, "position %.6g", run["rmse"]["position"].get<double>());
  CHECK(contains(estimate.out, expected));
}

TEST_CASE("an existing output folder is left untouched without --force", "[runner]") {
  Sandbox box;
  box.write("small.json", smallStudy());
  fs::create_directory(box.work / "out");
  std::ofstream(box.work / "out/precious.txt") << "keep me\n";
  const auto refused = box.run("run small.json --out out");
  checkOneLineError(refused, {"'out'", "--force"});
  CHECK(box.files("out") == std::vector<std::string>{"precious.txt"});
  CHECK(box.files() == std::vector<std::string>{"out", "small.json"});

  // --force replaces only a folder that looks like mbobs results.
  const auto stillRefused = box.run("run small.json --out out --force");
  checkOneLineError(stillRefused, {"manifest.json", "not replaced"});
  CHECK(readFile(box.work / "out/precious.txt") == "keep me\n");

  REQUIRE(box.run("run small.json --out results").exitCode == 0);
  const auto first = readJson(box.work / "results/manifest.json")["execution"]["finished_utc"];
  checkOneLineError(box.run("run small.json --out results"), {"results", "--force"});
  std::ofstream(box.work / "results/old-file") << "x";
  REQUIRE(box.run("run small.json --out results --force").exitCode == 0);
  CHECK_FALSE(fs::exists(box.work / "results/old-file"));  // replaced as a whole
  CHECK(fs::exists(box.work / "results/results.json"));
  CHECK(box.files() == std::vector<std::string>{"out", "results", "small.json"});
  (void)first;
}

TEST_CASE("a diverging run is recorded as diverged at its step and the study goes on", "[runner]") {
  Sandbox box;
  json study = smallStudy();
  study["repetitions"] = 1;
  study["filters"] = json::parse(R"([{"plugin": "errorEKF"},
      {"name": "breaks", "plugin": "scripted-filter", "parameters": {"nan_at_step": 37}},
      {"plugin": "DEKF"}])");
  box.write("diverge.json", study);
  const auto r = box.run("--plugins " + std::string(MBOBS_RUNNER_FIXTURE_DIR) + " run diverge.json --out out --jobs 2");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);  // a divergence is a result, not a failure of the program
  const json results = readJson(box.work / "out/results.json");
  REQUIRE(results["runs"].size() == 6);
  CHECK(results["complete"] == true);
  for (const auto& run : results["runs"]) {
    INFO(run.dump());
    if (run["filter"] == "breaks") {
      CHECK(run["status"] == "diverged");
      CHECK(run["diverged_at_step"] == 37);
      CHECK(contains(run["message"], "non-finite"));
      CHECK(run["cost"]["us_per_step"].is_null());
      // No RMSE to be sorted with the runs that tracked: its figures over the 36 steps before
      // are under their own name.
      CHECK(run["rmse"].is_null());
      checkFigures(run["rmse_until_divergence"], 1);
      CHECK(run["uncorrected_rmse"]["position"].is_number());
    } else {
      CHECK(run["status"] == "ok");
      CHECK(run["diverged_at_step"].is_null());
      CHECK(run["rmse_until_divergence"].is_null());
      checkFigures(run["rmse"], 1);
    }
  }
  // results.csv: the diverged rows have empty rmse_* cells and the figure in its own column.
  const auto csv = csvLines(box.work / "out/results.csv");
  REQUIRE(csv.size() == 7);
  const auto cells = [](const std::string& line) {
    std::vector<std::string> out;
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
    return out;
  };
  const auto header = cells(csv[0]);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    REQUIRE(it != header.end());
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t status = column("status"), rmse = column("rmse_position");
  const std::size_t until = column("rmse_until_divergence_position");
  for (std::size_t i = 1; i < csv.size(); ++i) {
    const auto row = cells(csv[i]);
    INFO(csv[i]);
    REQUIRE(row.size() > until);
    CHECK(row[rmse].empty() == (row[status] == "diverged"));
    CHECK(row[until].empty() == (row[status] != "diverged"));
  }
  const std::string report = readFile(box.work / "out/report.md");
  CHECK(contains(report, "diverged (step 37)"));
  CHECK(contains(report, "## Runs that did not finish"));
  CHECK(contains(report, "| position RMSE until then |"));
  CHECK(contains(report, "Did not run to the end: breaks on gyro coupler (diverged at step 37)"));
  // merge reads the diverged runs back as they were written.
  REQUIRE(box.run("merge out --out merged").exitCode == 0);
  CHECK(withoutTiming(readJson(box.work / "merged/results.json"))["runs"] == withoutTiming(results)["runs"]);
}

TEST_CASE("a run whose plugin throws is recorded as failed, the others complete, exit code 1", "[runner]") {
  Sandbox box;
  json study = smallStudy();
  study["repetitions"] = 1;
  study["sensor_sets"].erase(1);
  study["filters"] = json::parse(R"([{"name": "throws", "plugin": "scripted-filter", "parameters": {"throw_at_step": 5}},
      {"plugin": "DEKF"}])");
  box.write("fail.json", study);
  const auto r = box.run("--plugins " + std::string(MBOBS_RUNNER_FIXTURE_DIR) + " run fail.json --out out");
  CHECK(r.exitCode == 1);
  const json results = readJson(box.work / "out/results.json");
  REQUIRE(results["runs"].size() == 2);
  CHECK(results["runs"][0]["status"] == "failed");
  CHECK(contains(results["runs"][0]["message"], "scripted-filter"));
  CHECK(contains(results["runs"][0]["message"], "step failed on purpose"));
  CHECK(results["runs"][0]["rmse"].is_null());
  CHECK(results["runs"][1]["status"] == "ok");
}

TEST_CASE("a run out of memory beside others runs again alone, out of memory alone, it is failed", "[runner]") {
  Sandbox box;
  json study = smallStudy();
  study["repetitions"] = 1;
  study["sensor_sets"].erase(1);
  study["timing_repetitions"] = 1;
  const std::string marks = (box.work / "marks.txt").string();  // a line per out-of-memory throw
  const json tight = {{"out_of_memory_beside_others", true}, {"mark_file", marks}};
  study["filters"] = json::array({json{{"name", "tight"}, {"plugin", "scripted-filter"}, {"parameters", tight}},
                                  json{{"name", "also tight"}, {"plugin", "scripted-filter"}, {"parameters", tight}}});
  box.write("tight.json", study);
  const std::string plugins = "--plugins " + std::string(MBOBS_RUNNER_FIXTURE_DIR);
  const auto parallel = box.run(plugins + " run tight.json --out parallel --jobs 2");
  INFO(parallel.err);
  CHECK(parallel.exitCode == 0);
  const auto marksIn = [&] {
    const std::string text = fs::exists(box.work / "marks.txt") ? readFile(box.work / "marks.txt") : "";
    return std::count(text.begin(), text.end(), '\n');
  };
  const auto thrown = marksIn();
  CHECK(thrown >= 1);  // the two runs overlapped and at least one ran out of memory, then ran again
  const auto alone = box.run(plugins + " run tight.json --out alone --jobs 1");
  CHECK(alone.exitCode == 0);
  CHECK(marksIn() == thrown);  // one at a time: never
  const json results = readJson(box.work / "parallel/results.json");
  REQUIRE(results["runs"].size() == 2);
  for (const auto& run : results["runs"]) CHECK(run["status"] == "ok");
  CHECK(withoutTiming(results)["runs"] == withoutTiming(readJson(box.work / "alone/results.json"))["runs"]);

  study["filters"][0] = json{{"plugin", "DEKF"}};
  study["filters"][1]["parameters"] = json{{"out_of_memory_at_step", 3}};
  box.write("short.json", study);
  const auto r = box.run(plugins + " run short.json --out short --jobs 2");
  CHECK(r.exitCode == 1);
  const json failed = readJson(box.work / "short/results.json");
  REQUIRE(failed["runs"].size() == 2);
  CHECK(failed["runs"][0]["status"] == "ok");
  CHECK(failed["runs"][1]["status"] == "failed");
  CHECK(contains(failed["runs"][1]["message"], "out of memory while running 'also tight'"));
  CHECK(failed["runs"][1]["rmse"].is_null());
}

TEST_CASE("validate accepts the shipped configs", "[runner]") {
  Sandbox box;
  for (const char* config : {"configs/comparison-fourbar.json", "configs/comparison-fivebar.json",
                             "configs/slider-crank.json"}) {
    const auto r = box.run("validate '" + sourceDir() + "/" + config + "'");
    INFO(config << ": " << r.err);
    CHECK(r.exitCode == 0);
    CHECK(contains(r.out, ": ok: "));
    CHECK(r.err.empty());
  }
  const auto reference = box.run("validate --reference-tuning '" + sourceDir() + "/configs/comparison-fivebar.json'");
  CHECK(reference.exitCode == 0);
  CHECK(box.files().empty());  // nothing written
}

TEST_CASE("Ctrl-C stops between runs, writes what finished, marks it incomplete, exits 130", "[runner]") {
  Sandbox box;
  json study = smallStudy();
  study["repetitions"] = 60;  // 240 short runs, a few seconds in all
  study["timing_repetitions"] = 1;
  box.write("long.json", study);
  // Interrupted after the third finished run.
  const int status = interruptWhen(box, {"run", "long.json", "--out", "out", "--jobs", "1"}, "[3/", 20, SIGINT);
  INFO(readFile(box.capture / "err"));
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  const json results = readJson(box.work / "out/results.json");
  CHECK(results["complete"] == false);
  CHECK(results["runs"].size() >= 3);
  CHECK(results["runs"].size() < 240);
  CHECK(results["grid_runs"] == 240);
  CHECK(contains(readFile(box.work / "out/report.md"), "Incomplete study"));
  CHECK(readJson(box.work / "out/manifest.json")["complete"] == false);
  CHECK(box.files() == std::vector<std::string>{"long.json", "out"});
  // An incomplete shard cannot be merged.
  checkOneLineError(box.run("merge out --out merged"), {"incomplete"});
}

TEST_CASE("an experiment using every feature of docs/experiment-format.md validates and runs", "[runner]") {
  Sandbox box;
  box.write("every.json", json::parse(R"({
    "name": "every feature",
    "note": "model parameters, model errors as a dimension, multirate, accelerometer with kappa, filter parameters, a filter on some sets only, an override",
    "model": {"plugin": "fourbar", "parameters": {"gravity_m_s2": -9.81}},
    "model_errors": [
      {"name": "demo errors", "kinds": ["gravity", "initial_position"], "scale": 1},
      {"name": "exact model", "kinds": []}
    ],
    "sensor_sets": [
      {"name": "slow encoder", "note": "multirate",
       "sensors": [{"plugin": "encoder", "attach": "crank", "period_s": 0.05},
                   {"plugin": "gyroscope", "attach": "coupler", "sigma": 9.839439e-4}]},
      {"name": "acc crank perpendicular",
       "sensors": [{"plugin": "accelerometer", "attach": "crank", "position_m": [2, 0],
                    "axis_angle_rad": 1.5707963267948966, "std_scale": 2}]}
    ],
    "filters": [
      {"plugin": "errorEKF"},
      {"plugin": "UKF", "parameters": {"alpha": 1e-3}},
      {"name": "DEKF slow plant", "plugin": "DEKF", "parameters": {"transition_noise_zpp": 0.01},
       "sensor_sets": ["slow encoder"],
       "overrides": [{"sensor_sets": ["slow encoder"], "parameters": {"transition_noise_zpp": 0.05},
                      "note": "a little more plant noise between the slow readings"}]}
    ],
    "dt": 0.005,
    "duration": 0.5,
    "repetitions": 2,
    "seed": 10,
    "timing_repetitions": 1,
    "output": {"plots": false, "history_csv": true}
  })"));
  const auto valid = box.run("validate every.json");
  INFO(valid.err);
  REQUIRE(valid.exitCode == 0);
  CHECK(contains(valid.out, "20 runs (2 sensor sets x 3 filters x 2 model errors x 2 repetitions)"));
  const auto r = box.run("run every.json --out out");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const json results = readJson(box.work / "out/results.json");
  REQUIRE(results["runs"].size() == 20);
  int tuned = 0;
  for (const auto& run : results["runs"]) {
    CHECK(run["status"] == "ok");
    CHECK(fs::exists(box.work / "out" / run["files"]["history"].get<std::string>()));
    tuned += run["tuning"] == "override";
  }
  CHECK(tuned == 4);  // DEKF on the slow encoder, 2 model errors × 2 repetitions
  // The exact model's uncorrected RMSE is zero: the filters' model is the truth.
  CHECK(results["runs"].back()["model_error"] == "exact model");
  CHECK(results["runs"].back()["uncorrected_rmse"]["position"] == 0.0);
  const std::string report = readFile(box.work / "out/report.md");
  CHECK(contains(report, "## Model error: demo errors"));
  CHECK(contains(report, "## Model error: exact model"));
  CHECK(contains(report, "## Tuning"));
  CHECK(contains(report, "a little more plant noise"));
  // --reference-tuning drops the override.
  REQUIRE(box.run("run every.json --out reference --reference-tuning").exitCode == 0);
  const auto reference = readJson(box.work / "reference/results.json");  // kept: the loop reads into it
  for (const auto& run : reference["runs"]) CHECK(run["tuning"] == "base");
}

TEST_CASE("a command line that is not UTF-8 is written into the manifest, not refused", "[runner]") {
  // JSON holds only UTF-8: the byte 0xFF of the folder name reaches manifest.json as U+FFFD
  // instead of making the JSON library throw after the study ran (which lost it, exit 1).
  Sandbox box;
  json study = smallStudy();
  study["repetitions"] = 1;
  study["duration"] = 0.2;
  box.write("s.json", study);
  const auto r = box.run("run s.json --out \"$(printf 'out\\377')\"");
  INFO(r.err);
  REQUIRE(r.exitCode == 0);
  const fs::path folder = box.work / "out\xff";
  REQUIRE(fs::is_directory(folder));
  const json manifest = readJson(folder / "manifest.json");
  CHECK(manifest["command"].back() == "out\xef\xbf\xbd");
  CHECK(readJson(folder / "results.json")["runs"].size() == 4);  // 2 sensor sets x 2 filters
}

// docs/errors.md, "Results folders read by merge": a hand-edited or hostile results folder is
// refused with exit code 2 and one line naming the file and the key; merge never writes
// outside --out, never reads outside the shard folders, and never crashes.
#include <fstream>

#include <sys/stat.h>

#include <catch2/catch.hpp>

#include "support.hpp"

using namespace runner_test;
using nlohmann::json;

namespace {

/// Shards s1 and s2 of a short study with history files, in `box`.
void runShards(const Sandbox& box) {
  json study = smallStudy();
  study["duration"] = 0.1;
  study["repetitions"] = 1;
  study["timing_repetitions"] = 1;
  study["output"] = {{"plots", false}, {"history_csv", true}};
  box.write("small.json", study);
  for (const char* k : {"1", "2"})
    REQUIRE(box.run(std::string("run small.json --shard ") + k + "/2 --out s" + k).exitCode == 0);
}

/// Applies `edit` to shard/results.json, then merge must refuse with every part and write nothing.
template <class Edit>
void mergeRefused(const Sandbox& box, const std::string& shard, Edit&& edit, const std::vector<std::string>& parts) {
  const fs::path file = box.work / shard / "results.json";
  const std::string original = readFile(file);
  json results = json::parse(original);
  edit(results);
  std::ofstream(file) << results.dump(1);
  checkOneLineError(box.run("merge s1 s2 --out x/m"), parts);
  CHECK_FALSE(fs::exists(box.work / "x/m"));
  std::ofstream(file) << original;
}

}  // namespace

TEST_CASE("errors: results folder: a run's file that leaves its folder", "[runner][errors][merge]") {
  Sandbox box;
  runShards(box);
  fs::create_directory(box.work / "x");
  std::ofstream(box.work / "victim.txt") << "kept";
  std::ofstream(box.work / "x/victim.txt") << "kept";
  for (const std::string path : {"../victim.txt", "runs/../../victim.txt", "/etc/passwd", "results.json",
                                 "runs/", "runs//x.csv", "runs/./x.csv"}) {
    INFO(path);
    mergeRefused(box, "s2", [&](json& r) { r["runs"][0]["files"]["history"] = path; },
                 {"s2/results.json: /runs/0/files/history: expected null or a relative path under runs/ "
                  "(no '..', not absolute), got string \"" + path + "\""});
  }
  mergeRefused(box, "s1", [&](json& r) { r["runs"][1]["files"]["plot"] = "/tmp/x.png"; },
               {"s1/results.json: /runs/1/files/plot: expected null or a relative path under plots/"});
  CHECK(readFile(box.work / "x/victim.txt") == "kept");
  CHECK(readFile(box.work / "victim.txt") == "kept");
  // The folder is fine again: it merges.
  CHECK(box.run("merge s1 s2 --out x/m").exitCode == 0);
}

TEST_CASE("errors: results folder: a symbolic link out of the shard folder", "[runner][errors][merge]") {
  Sandbox box;
  runShards(box);
  const json results = readJson(box.work / "s2/results.json");
  const std::string history = results["runs"][0]["files"]["history"];
  fs::create_directory(box.work / "outside");
  std::ofstream(box.work / "outside/secret.csv") << "secret";
  fs::remove(box.work / "s2" / history);
  fs::create_symlink(box.work / "outside/secret.csv", box.work / "s2" / history);
  checkOneLineError(box.run("merge s1 s2 --out m"),
                    {"s2/results.json: /runs/0/files/history: expected a file inside 's2', got '" + history + "'",
                     "outside/secret.csv' (a symbolic link out of the folder)"});
  CHECK_FALSE(fs::exists(box.work / "m"));
  // A FIFO in its place is not a file (copying it would wait for a writer).
  fs::remove(box.work / "s2" / history);
  REQUIRE(::mkfifo((box.work / "s2" / history).c_str(), 0644) == 0);
  checkOneLineError(box.run("merge s1 s2 --out m"),
                    {"s2/results.json: /runs/0/files/history: expected a regular file, got '" + history + "'"});
  CHECK_FALSE(fs::exists(box.work / "m"));
}

TEST_CASE("errors: results folder: a shard count or index out of range", "[runner][errors][merge]") {
  Sandbox box;
  runShards(box);
  mergeRefused(box, "s1", [](json& r) { r["shard"] = {{"index", 1}, {"count", 0}}; },
               {"s1/results.json: /shard/count: expected an integer from 1 to 1000000, got number 0"});
  mergeRefused(box, "s1", [](json& r) { r["shard"] = {{"index", 3}, {"count", 2}}; },
               {"s1/results.json: /shard/index: expected an integer from 1 to count = 2, got number 3"});
  mergeRefused(box, "s2", [](json& r) { r["runs"][0]["index"] = 1e12; },
               {"s2/results.json: /runs/0/index: expected a run index (a non-negative integer), got number 1000000000000"});
  mergeRefused(box, "s2", [](json& r) { r["runs"][0]["index"] = 1000000000000LL; },
               {"s2/results.json: /runs/0/index: expected a run index (a non-negative integer), got number "
                "1000000000000"});
  mergeRefused(box, "s2", [](json& r) { r["runs"][0]["repetition"] = -1; },
               {"s2/results.json: /runs/0/repetition: expected a repetition (a non-negative integer), got number -1"});
  mergeRefused(box, "s2", [](json& r) { r["runs"][0]["health"]["updates"] = 2.5; },
               {"s2/results.json: /runs/0/health/updates: expected a non-negative integer, got number 2.5"});
}

TEST_CASE("errors: results folder: a value of the wrong type", "[runner][errors][merge]") {
  Sandbox box;
  runShards(box);
  mergeRefused(box, "s1", [](json& r) { r["complete"] = "yes"; },
               {"s1/results.json: /complete: expected true or false, got string \"yes\""});
  mergeRefused(box, "s2", [](json& r) { r["shard"] = "2/2"; },
               {"s2/results.json: /shard: expected null or an object {\"index\": K, \"count\": N}, got string \"2/2\""});
  mergeRefused(box, "s2", [](json& r) { r["runs"][0]["diverged_at_step"] = "x"; },
               {"s2/results.json: /runs/0/diverged_at_step: expected null or a step (a non-negative integer), got "
                "string \"x\""});
  mergeRefused(box, "s2", [](json& r) { r["runs"][0]["status"] = "fine"; },
               {"s2/results.json: /runs/0/status: expected \"ok\", \"diverged\" or \"failed\", got string \"fine\""});
  mergeRefused(box, "s2", [](json& r) { r["runs"][0]["rmse"]["dofs"] = {1}; },
               {"s2/results.json: /runs/0/rmse/dofs/0: expected a string, got number 1"});
  // A run that says it diverged cannot also carry an RMSE (nor an ok run figures until a divergence).
  mergeRefused(box, "s2", [](json& r) { r["runs"][0]["status"] = "diverged"; },
               {"s2/results.json: /runs/0/rmse: expected null for a run of status \"diverged\", got object"});
  mergeRefused(box, "s2", [](json& r) { r["runs"][0]["rmse_until_divergence"] = r["runs"][0]["rmse"]; },
               {"s2/results.json: /runs/0/rmse_until_divergence: expected null for a run of status \"ok\", got object"});
  mergeRefused(box, "s2", [](json& r) { r["runs"][0].erase("seed"); },
               {"s2/results.json: /runs/0/seed: missing required key"});
  mergeRefused(box, "s2", [](json& r) { r["runs"] = json::array({1}); },
               {"s2/results.json: /runs/0: expected an object"});
  mergeRefused(box, "s2", [](json& r) { r["runs"] = 3; }, {"s2/results.json: /runs: expected an array of runs"});

  // manifest.json: the keys merge reads.
  const fs::path manifest = box.work / "s2/manifest.json";
  json edited = readJson(manifest);
  edited["host"]["cpu"] = 3;
  std::ofstream(manifest) << edited.dump();
  checkOneLineError(box.run("merge s1 s2 --out m"), {"s2/manifest.json: /host/cpu: expected a string, got number 3"});
  edited.erase("host");
  edited["reference_tuning"] = "no";
  std::ofstream(manifest) << edited.dump();
  checkOneLineError(box.run("merge s1 s2 --out m"),
                    {"s2/manifest.json: /reference_tuning: expected true or false, got string \"no\""});
  CHECK_FALSE(fs::exists(box.work / "m"));
}

TEST_CASE("errors: results folder: manifest.json or results.json that is not a file", "[runner][errors][merge]") {
  Sandbox box;
  runShards(box);
  fs::remove(box.work / "s2/results.json");
  fs::create_directory(box.work / "s2/results.json");
  checkOneLineError(box.run("merge s1 s2 --out m"), {"s2/results.json: cannot read: it is a folder, not a file"});
  fs::remove(box.work / "s2/results.json");
  fs::create_symlink("/dev/zero", box.work / "s2/results.json");
  checkOneLineError(box.run("merge s1 s2 --out m"),
                    {"s2/results.json: cannot read: it is not a regular file (a character device)"});
  CHECK_FALSE(fs::exists(box.work / "m"));
}

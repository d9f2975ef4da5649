// The runner library without the program: experiment parsing and its resolved form, the grid,
// the seeds and the shards.
#include <set>

#include <catch2/catch.hpp>

#include "mbobs/error.hpp"
#include "mbobs/runner/experiment.hpp"
#include "mbobs/runner/grid.hpp"
#include "support.hpp"

using namespace mbobs::runner;
using nlohmann::json;

TEST_CASE("an experiment's defaults and its resolved form", "[runner]") {
  json document = runner_test::smallStudy();
  document.erase("timing_repetitions");
  document.erase("model_errors");
  document.erase("seed");
  const Experiment e = parseExperiment(document, "small.json");
  CHECK(e.timingRepetitions == 5);
  CHECK(e.seed == 10);
  REQUIRE(e.modelErrors.size() == 1);
  CHECK(e.modelErrors[0].name == "gravity+initial_position");
  CHECK(e.steps() == 200);
  CHECK(e.filters[1].name == "DEKF");
  CHECK(e.sensorSets[1].sensors[0].parameters == json({{"attach", "crank"}, {"period_s", 0.01}}));
  // The resolved form is an experiment that resolves to itself.
  const json resolved = e.toJson();
  CHECK(parseExperiment(resolved, "resolved").toJson() == resolved);
  CHECK(resolved["timing_repetitions"] == 5);
}

TEST_CASE("the grid: order, restricted filters, seeds per repetition", "[runner]") {
  json document = runner_test::smallStudy();
  document["filters"].push_back({{"name", "only encoder"}, {"plugin", "DEKF"}, {"sensor_sets", {"encoder crank"}}});
  document["model_errors"] = json::parse(R"([{"kinds": ["gravity"]}, {"kinds": [], "name": "exact"}])");
  const Experiment e = parseExperiment(document, "x.json");
  CHECK(e.modelErrors[0].name == "gravity");
  const auto grid = expandGrid(e);
  // 2 model errors × (gyro: 2 filters + encoder: 3 filters) × 2 repetitions
  REQUIRE(grid.size() == 20);
  for (std::size_t i = 0; i < grid.size(); ++i) CHECK(grid[i].index == static_cast<int>(i));
  CHECK(grid[0].modelError == 0);
  CHECK(grid[0].sensorSet == 0);
  CHECK(grid[0].filter == 0);
  CHECK(grid[1].repetition == 1);
  CHECK(grid[2].filter == 1);
  CHECK(grid[4].sensorSet == 1);
  CHECK(grid[8].filter == 2);
  CHECK(grid[10].modelError == 1);
  for (const auto& run : grid) {
    CHECK(run.seed == repetitionSeed(7, run.repetition));  // smallStudy's seed
    CHECK_FALSE((run.sensorSet == 0 && run.filter == 2));
  }
}

TEST_CASE("seeds: deterministic, distinct per repetition and per experiment seed", "[runner]") {
  CHECK(repetitionSeed(10, 0) == repetitionSeed(10, 0));
  std::set<std::uint64_t> seeds;
  for (std::uint64_t seed : {0ull, 1ull, 10ull, 11ull})
    for (int r = 0; r < 100; ++r) seeds.insert(repetitionSeed(seed, r));
  CHECK(seeds.size() == 400);  // seed 10 repetition 1 is not seed 11 repetition 0
  CHECK(repetitionSeed(10, 0) != 10);
}

TEST_CASE("shards: disjoint, together the whole grid, K/N parsed strictly", "[runner]") {
  json document = runner_test::smallStudy();
  document["repetitions"] = 5;
  const auto grid = expandGrid(parseExperiment(document, "x.json"));
  std::set<int> all;
  for (int k = 1; k <= 3; ++k) {
    const auto slice = selectShard(grid, Shard::parse(std::to_string(k) + "/3", "--shard"));
    CHECK(slice.size() >= grid.size() / 3);
    for (const auto& run : slice) CHECK(all.insert(run.index).second);
  }
  CHECK(all.size() == grid.size());
  CHECK(selectShard(grid, Shard::parse("1/1", "--shard")).size() == grid.size());
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0", "1/3x", "-1/3", ""})
    CHECK_THROWS_AS(Shard::parse(bad, "--shard"), mbobs::InputError);
}

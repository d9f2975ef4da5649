#pragma once
/// Combining shard folders (`mbobs run --shard K/N`) into the folder the unsharded study would
/// have written: the same results.json (apart from the cost figures, which each shard measured
/// on its own), results.csv, report.md and plots, with a manifest that lists the shards.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mbobs/runner/execution.hpp"
#include "mbobs/runner/experiment.hpp"
#include "mbobs/runner/grid.hpp"
#include "mbobs/runner/output_folder.hpp"

namespace mbobs::runner {

struct ShardFolder {
  std::filesystem::path folder;
  nlohmann::json manifest;
  Shard shard;
  std::vector<RunResult> runs;
};

struct MergedStudy {
  Experiment experiment;  ///< parsed from the shards' resolved experiment
  std::vector<ShardFolder> shards;  ///< by shard index
  std::vector<RunResult> runs;      ///< the whole grid, by run index
  bool referenceTuning = false;
  std::string timing;  ///< "sequential" if every shard timed sequentially, else "parallel"
};

/// Reads and checks the shard folders: the same resolved experiment and options, shards
/// 1..N each exactly once, each complete, together exactly the grid. InputError naming the
/// folder otherwise.
MergedStudy readShards(const std::vector<std::string>& folders);

/// Copies each run's history CSV and plot from its shard folder into `folder`.
void copyRunFiles(const MergedStudy& study, const OutputFolder& folder);

/// The merged manifest: the first shard's, with the merge command, no shard, and one entry per
/// shard (folder, host, git, build, execution) under "merged_from".
nlohmann::json mergedManifest(const MergedStudy& study, const std::vector<std::string>& command);

}  // namespace mbobs::runner

#pragma once
/// manifest.json: what is needed to reproduce a study folder. The resolved experiment (a valid
/// experiment file itself), the seeds and their rule, the git commit, compiler and flags, the
/// CPU, the plugins used (name, version, file) and the parameters every filter resolved to.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mbobs/runner/experiment.hpp"
#include "mbobs/runner/grid.hpp"
#include "mbobs/runner/instantiate.hpp"

namespace mbobs::runner {

struct ManifestInput {
  const Experiment* experiment = nullptr;
  const ValidationSummary* objects = nullptr;
  std::vector<std::string> command;  ///< argv
  bool referenceTuning = false;
  Shard shard;
  std::size_t gridRuns = 0;
  std::size_t runsHere = 0;  ///< runs finished in this folder
  bool complete = true;
  int jobs = 1;
  std::string timing;  ///< "sequential" or "parallel"
  double wallSeconds = 0.0;
  std::string startedUtc;
};

nlohmann::json buildManifest(const ManifestInput& input);

/// "model name" of /proc/cpuinfo, or "unknown".
std::string cpuModel();
/// ISO 8601, UTC, seconds.
std::string utcNow();
/// The commit of the source tree: `git rev-parse HEAD` there at run time if it works, else
/// the commit at configure time, else "unknown". Sets `dirty` (null if unknown) and `how`.
nlohmann::json gitCommit();

}  // namespace mbobs::runner

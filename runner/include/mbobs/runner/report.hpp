#pragma once
/// report.md: the study's tables as the 2017 comparison lays them out (filters as rows, sensor
/// sets as columns, the uncorrected model as a last row): RMSE of position, velocity and
/// acceleration, µs per step; consistency and numerical health; the runs that did not finish;
/// the tuning overrides; how cost was measured; and a short automatic reading of which filter
/// wins where. A pure function of the experiment, the runs and this context.
#include <string>
#include <vector>

#include "mbobs/runner/execution.hpp"
#include "mbobs/runner/experiment.hpp"
#include "mbobs/runner/grid.hpp"

namespace mbobs::runner {

struct ReportContext {
  bool complete = true;
  Shard shard;  ///< a shard's own report covers only its slice
  std::size_t gridRuns = 0;
  /// How cost was measured: "sequential" or "parallel"; a merge passes what its shards did.
  std::string timing = "sequential";
  int jobs = 1;
  int mergedShards = 0;  ///< > 0 for a merged report
  std::string cpu;
  bool referenceTuning = false;
  std::string studyPlot;               ///< relative path of the accuracy-vs-cost plot, or ""
  std::vector<std::string> plotNotes;  ///< why plots are missing, if they are
};

std::string reportMarkdown(const Experiment& experiment, const std::vector<RunResult>& runs,
                           const ReportContext& context);

}  // namespace mbobs::runner

#pragma once
/// The files of `mbobs tune` (docs/tuning.md): tuned.json (the parameters ready to paste as an
/// override, the objective before and after on the tuning and the held-out seeds, the seeds),
/// convergence.dat and its gnuplot script (objective and best so far against evaluations) and
/// report.md (what was searched, the before/after table, the plot).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mbobs/runner/experiment.hpp"
#include "mbobs/runner/tuning.hpp"

namespace mbobs::runner {

struct TuneOutcome {
  const Experiment* experiment = nullptr;
  const TunePlan* plan = nullptr;
  const TuneSearchResult* search = nullptr;
  std::vector<double> start, found;  ///< values in the order of plan->parameters
  TuningOverride foundOverride;          ///< the found values as an override (parameters, std_scale)
  nlohmann::json parameters, sensors;  ///< its parameters / the found κ as sensor entries' std_scale
  /// On the held-out seeds: the start, the found values, the set's hand-found override (if the
  /// plan has one); absent when not run (a log, --held-out 0, an interruption).
  std::optional<TuneEvaluation> heldOutBefore, heldOutAfter, heldOutOverride;
  bool complete = true;
  double wallSeconds = 0.0;
  int jobs = 1;
  std::vector<std::string> notes;  ///< said in report.md (and tuned.json "notes")
};

nlohmann::json tunedJson(const TuneOutcome& outcome);
/// Columns: evaluation (1-based), objective, best so far, failed runs, phase.
std::string convergenceData(const TuneSearchResult& search);
/// Draws `png` from `data` (both relative to the folder gnuplot runs in).
std::string convergenceScript(const TuneOutcome& outcome, const std::string& data, const std::string& png);
/// `plot`: the PNG's path relative to the report, "" if none was drawn.
std::string tuneReportMarkdown(const TuneOutcome& outcome, const std::string& plot);

}  // namespace mbobs::runner

#pragma once
/// results.json and results.csv. The keys of results.json are a contract (docs/experiment-format.md):
///
///   {"experiment": NAME, "complete": bool, "shard": null | {"index", "count"}, "grid_runs": N,
///    "runs": [ {"index", "model", "sensor_set", "filter", "filter_plugin", "tuning",
///               "model_error", "repetition", "seed", "dt", "steps",
///               "rmse": {"position", "velocity", "acceleration",
///                        "position_per_dof", "velocity_per_dof", "acceleration_per_dof", "dofs"},
///               "rmse_until_divergence": {...the same...} | null,
///               "uncorrected_rmse": {...the same...},
///               "cost": {"us_per_step", "real_time_factor", "timing_repetitions", "concurrent"},
///               "consistency": {"nees_mean", "nees_dimension", "nis_mean"},
///               "health": {"updates", "skipped_non_finite", "not_positive_definite",
///                          "non_converged_iterations", "gated"},
///               "outputs_rmse": {"<output>": {"filter", "uncorrected"}} (only for a model
///                               with outputs; null for a failed run),
///               "outputs_rmse_until_divergence": {...the same...} | null (beside outputs_rmse),
///               "status": "ok" | "diverged" | "failed", "diverged_at_step", "message",
///               "files": {"history", "plot"}} ] }
///
/// Figures that do not exist are null (the RMSE of a failed run or of a replayed log without
/// truth, the cost of a run that diverged, nis_mean of a filter that forms no innovation
/// covariance). Only a run of status ok has rmse and outputs_rmse: a diverged run's figures,
/// which cover only the steps before it diverged, are under the *_until_divergence keys
/// (RunResult keeps them in rmse and outputsRmse either way).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mbobs/runner/execution.hpp"
#include "mbobs/runner/grid.hpp"

namespace mbobs::runner {

/// What results.json holds besides the runs.
struct ResultsHeader {
  std::string experiment;
  bool complete = true;
  Shard shard;               ///< whole() for an unsharded (or merged) study
  std::size_t gridRuns = 0;  ///< runs in the whole grid
};

nlohmann::json runToJson(const RunResult& run);
/// Inverse of runToJson (for merge), strict: every key of a run with its type and range, and
/// the files as relative paths under runs/ and plots/ (never leaving the results folder).
/// Throws InputError "FILE: PATH/key: expected ..., got ..." (PATH the run's JSON Pointer).
RunResult runFromJson(const nlohmann::json& run, const std::string& file, const std::string& path);

nlohmann::json resultsToJson(const ResultsHeader& header, const std::vector<RunResult>& runs);

/// One row per run, the same figures (per-DOF columns named after the DOFs), RFC 4180 quoting.
std::string resultsCsv(const std::vector<RunResult>& runs);

}  // namespace mbobs::runner

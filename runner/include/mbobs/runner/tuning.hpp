#pragma once
/// `mbobs tune`: a filter's noise parameters searched to minimise an objective over an
/// experiment's Monte Carlo repetitions of one filter on one sensor set (docs/tuning.md).
///  - TuneOptions: what the user asked (typed, defaults here), checked against the experiment
///    and its plugins by planTuning(), which resolves every default into a TunePlan;
///  - TuneEvaluator: one parameter vector → the objective, its runs carried out in-process on
///    the study runner's thread pool and reduced in the order of the runs (any --jobs gives the
///    same bits);
///  - searchTuning(): NLopt's CRS2 (global, seeded) then Subplex (local) on log10 of every value.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mbobs/runner/execution.hpp"
#include "mbobs/runner/experiment.hpp"
#include "mbobs/runner/grid.hpp"

namespace mbobs::runner {

/// What is minimised, per run, then averaged over the runs (model errors × repetitions).
struct TuneObjective {
  enum class Kind {
    rmse,      ///< "rmse": mean position RMSE of the DOFs
    weighted,  ///< "rmse:WP,WV,WA": WP·position + WV·velocity + WA·acceleration RMSE (means over DOFs)
    output,    ///< "output:NAME": the RMSE of model output NAME (over the instants with a reference)
    nees,      ///< "nees": |ln(mean NEES / its dimension)| (needs the truth of every state)
    nis,       ///< "nis": |ln(mean NIS / mean channels applied)| (needs no truth)
  };
  Kind kind = Kind::rmse;
  double weights[3] = {1.0, 0.0, 0.0};
  std::string output;
  /// The text it was parsed from, canonical ("rmse", "rmse:1,0.1,0", "output:NAME", ...).
  std::string name() const;
  /// Throws InputError naming `option` for anything else.
  static TuneObjective parse(const std::string& text, const std::string& option);
};

/// Bounds given by the user for one key ("--bounds KEY=LO:HI").
struct TuneBounds {
  std::string key;
  double lower = 0.0, upper = 0.0;
};

struct TuneOptions {
  std::string filter;     ///< the filter's name in the experiment (its "name", default its plugin)
  std::string sensorSet;  ///< a sensor set it runs on
  /// Keys to search: the filter's parameters, or "std_scale:LABEL" (κ of the sensor LABEL of the
  /// set, bounds [0.1, 10]). Empty: every parameter the filter declares tunable.
  std::vector<std::string> parameters;
  std::vector<TuneBounds> bounds;  ///< replace the declared bounds of these keys
  TuneObjective objective;
  int budget = 100;          ///< evaluations (parameter vectors), including the start
  int repetitions = 0;       ///< tuning repetitions; 0: the experiment's "repetitions"
  int heldOut = 10;          ///< repetitions on fresh seeds for the held-out check (0: none)
  std::uint64_t searchSeed = 1;  ///< seed of the global search's random points
  bool referenceTuning = false;  ///< start from the filter's own parameters, not the set's override
};

/// One searched value: key, bounds (log scale), and the start: the value in force (scored as
/// "before"), and where the search starts, that value clamped into the bounds.
struct TuneParameter {
  std::string key;
  double lower = 0.0, upper = 0.0;
  double start = 0.0;
  double searchStart = 0.0;
  bool clamped = false;  ///< searchStart != start (outside the bounds, or 0)
  int sensor = -1;       ///< std_scale: the sensor's index in the set; −1: a filter parameter
};

/// TuneOptions resolved against an experiment: every index, default and seed.
struct TunePlan {
  TuneOptions options;
  int filter = 0, sensorSet = 0;
  std::vector<TuneParameter> parameters;
  std::vector<RunSpec> tuningRuns, heldOutRuns;
  /// The override keys and κ written beside the searched ones: the set's override (its other
  /// keys, e.g. riccati_substeps, and its std_scale), or none with referenceTuning.
  TuningOverride start;
  /// The set's hand-found override (with referenceTuning, when the filter has one there): its
  /// values of the searched keys, scored on the held-out seeds beside the tuned ones.
  std::optional<std::vector<double>> overrideValues;
  TuningOverride handFound;  ///< that override (all its keys and κ)
};

/// Checks `options` against `experiment` and the plugins; InputError naming the option (or the
/// key) otherwise: an unknown filter, set or parameter, bounds that are empty or not > 0, a
/// budget below 1, an objective whose truth the input lacks.
TunePlan planTuning(const Experiment& experiment, const TuneOptions& options);

/// The objective of one parameter vector.
struct TuneEvaluation {
  std::vector<double> values;  ///< in the order of TunePlan::parameters
  double objective = 0.0;      ///< what the search minimises (with the failure penalty)
  double mean = 0.0;           ///< mean objective of the runs that did not fail (NaN if none)
  int runs = 0, failed = 0;    ///< failed: diverged or failed runs
  int undefined = 0;           ///< runs that finished without what the objective needs (no NIS, no truth)
  std::vector<double> perRun;  ///< each run's objective, in the order of the runs (NaN: failed)
  bool complete = true;        ///< false: interrupted before every run finished
};

/// Added to the objective per failed run, as a fraction of the runs: a parameter vector with a
/// diverged run is worse than any with none, and fewer failures are better.
inline constexpr double kTuneFailurePenalty = 1e6;

class TuneEvaluator {
public:
  /// `experiment` is copied: the evaluator changes the copy's parameters between evaluations.
  TuneEvaluator(const Experiment& experiment, const TunePlan& plan, int jobs, const std::atomic<bool>* cancel);
  ~TuneEvaluator();
  TuneEvaluator(const TuneEvaluator&) = delete;
  TuneEvaluator& operator=(const TuneEvaluator&) = delete;

  /// `base`: the override keys and κ beside the searched ones (default TunePlan::start). The
  /// searched κ go into the filter's override, so no other filter's κ changes.
  TuneEvaluation evaluate(const std::vector<double>& values, const std::vector<RunSpec>& runs,
                          const TuningOverride* base = nullptr);
  /// The override of `values` (sensor set, parameters, std_scale), ready to paste.
  TuningOverride overrideOf(const std::vector<double>& values, const TuningOverride* base = nullptr) const;
  /// The sensor κ of `values`, to write as the sensor entries' std_scale instead (every filter).
  nlohmann::json sensorsJson(const std::vector<double>& values) const;

private:
  struct State;
  std::unique_ptr<State> state_;
};

struct TuneHistoryPoint {
  TuneEvaluation evaluation;
  double bestSoFar = 0.0;
  std::string phase;  ///< "start", "global", "local"
};

struct TuneSearchResult {
  std::vector<TuneHistoryPoint> history;  ///< every evaluation, in order
  std::size_t best = 0;                   ///< index into history
  bool complete = true;                   ///< false: interrupted
};

/// The search: the start, then CRS2 (NLOPT_GN_CRS2_LM) for about 60 % of the budget, then
/// Subplex (NLOPT_LN_SBPLX) from the best point until the budget is spent or it converges.
/// `progress` is called after every evaluation. Stops early (complete = false) when *cancel.
TuneSearchResult searchTuning(TuneEvaluator& evaluator, const TunePlan& plan,
                              const std::function<void(const TuneSearchResult&)>& progress,
                              const std::atomic<bool>* cancel);

}  // namespace mbobs::runner

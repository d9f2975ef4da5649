#pragma once
/// Running the runs of a study on a thread pool. Each run owns its models, sensors and filter;
/// the ground truth (deterministic) is simulated once per model error and shared read-only.
/// Results do not depend on the number of threads or the order in which runs finish.
///
/// Cost: runEstimation times only the filter steps. Unless `parallelTiming`, no two timed runs
/// overlap: with one job each run is timed as it runs; with more, the accuracy pass runs in
/// parallel and a second pass afterwards times the runs one at a time.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mbobs/estimation.hpp"
#include "mbobs/filter.hpp"
#include "mbobs/runner/experiment.hpp"
#include "mbobs/runner/grid.hpp"
#include "mbobs/runner/output_history.hpp"

namespace mbobs::runner {

/// RMSE of the DOFs: the mean over DOFs and the value per DOF.
struct DofFigures {
  double position = 0.0, velocity = 0.0, acceleration = 0.0;
  std::vector<double> positionPerDof, velocityPerDof, accelerationPerDof;
};

enum class RunStatus {
  ok,        ///< every step ran
  diverged,  ///< the estimate became non-finite (or the filter gave up) at divergedAtStep
  failed,    ///< the run could not be carried out (a plugin error, a failed ground truth)
};
const char* toString(RunStatus status);
RunStatus parseRunStatus(const std::string& text);

struct RunResult {
  RunSpec spec;
  bool done = false;  ///< false: not run (the study was interrupted first)
  std::string model, sensorSet, filter, filterPlugin, modelError;
  bool tuned = false;  ///< a tuning override was applied
  double dt = 0.0;
  long long steps = 0;  ///< filter steps of the protocol
  RunStatus status = RunStatus::ok;
  std::string message;
  long long divergedAtStep = -1;
  std::vector<std::string> dofNames;
  std::vector<int> dofIndices;  ///< the DOFs' columns in q (not written to results.json)
  /// Over the steps before a divergence; absent for a failed run.
  std::optional<DofFigures> rmse, uncorrectedRmse;
  /// Median over the timing repetitions; absent unless status ok (and the run was timed).
  std::optional<double> usPerStep, realTimeFactor;
  int timingRepetitions = 0;
  bool timedConcurrently = false;  ///< other timed runs ran at the same time
  std::optional<double> neesMean;
  int neesDimension = 0;
  /// Mean NIS over the steps with readings and the mean number of channels they applied
  /// (absent if the filter reports no NIS).
  std::optional<double> nisMean;
  double nisChannels = 0.0;
  FilterHealth health;
  /// The model's outputs (Model::outputNames; empty if it has none) and the RMSE of each against
  /// the true model's outputs at the true state, over the same steps as the DOF RMSE: of the
  /// filter model at the estimate, and of the filter model along the uncorrected trajectory.
  /// NaN where the truth is not known (a log without every coordinate's truth).
  std::vector<std::string> outputNames;
  std::vector<double> outputsRmse, outputsUncorrectedRmse;
  /// false: a replayed log without truth (rmse, uncorrected_rmse and NEES are absent).
  bool scored = true;
  std::string historyFile, plotFile;  ///< relative to the output folder, "" if none
};

struct StudyOptions {
  int jobs = 1;
  bool parallelTiming = false;
  bool referenceTuning = false;
  /// Keep each run's history (for plots and history CSV) and pass it to onHistory, called in
  /// the worker thread right after the run (before it is timed, if timed separately).
  std::function<bool(const RunSpec&)> wantsHistory;
  std::function<void(const RunResult&, const GroundTruth&, const EstimationResult&, const OutputHistory&)> onHistory;
  /// Called (serialized) after each run of a pass: pass name, runs done, runs in the pass.
  std::function<void(const std::string& pass, std::size_t done, std::size_t total, const RunResult&)> progress;
  /// Set (e.g. by SIGINT) to stop between runs; the runs not started stay done = false.
  const std::atomic<bool>* cancel = nullptr;
  /// false: no run is timed (once each, no timing pass; usPerStep stays absent and the study
  /// is complete without it): the accuracy figures alone, as `mbobs tune` needs them.
  bool timed = true;
};

struct StudyResult {
  std::vector<RunResult> runs;  ///< in the order of the given RunSpecs
  bool complete = true;         ///< every run done and timed
  /// "sequential" (no two timed runs overlapped) or "parallel" (--parallel-timing).
  std::string timingMode;
  int jobs = 1;
  double wallSeconds = 0.0;
};

StudyResult runStudy(const Experiment& experiment, const std::vector<RunSpec>& runs,
                     const StudyOptions& options);

/// Runs of one experiment again and again (`mbobs tune`): the objects' factory, a replayed log
/// and the ground truth of each model error are made once and kept. Between calls to run()
/// (never during one) the caller may change the experiment's filter parameters, overrides and
/// std_scale, which the ground truth does not depend on; nothing else.
class StudySession {
public:
  StudySession(const Experiment& experiment, bool referenceTuning);
  ~StudySession();
  StudySession(const StudySession&) = delete;
  StudySession& operator=(const StudySession&) = delete;
  /// As runStudy (options.referenceTuning is the session's).
  StudyResult run(const std::vector<RunSpec>& runs, const StudyOptions& options);

private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mbobs::runner

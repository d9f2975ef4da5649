#include "mbobs/runner/execution.hpp"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <exception>
#include <memory>
#include <mutex>
#include <new>
#include <thread>

#include "mbobs/error.hpp"
#include "thread_start.hpp"
#include "mbobs/estimation.hpp"
#include "mbobs/runner/instantiate.hpp"
#include "mbobs/runner/output_history.hpp"
#include "mbobs/runner/recorded_log.hpp"

namespace mbobs::runner {
// Named, not anonymous: StudySession::State holds one, and in a unity batch a class with external
// linkage may not have a member of an anonymous-namespace type (GCC's -Wsubobject-linkage).
namespace execution_detail {

/// The ground truth of each model error and filter model (StudyFactory::modelSlot), made by the
/// first run that needs it: simulated, or (with a "log") the log's truth and the uncorrected
/// filter model simulated as usual.
class GroundTruthCache {
public:
  GroundTruthCache(const StudyFactory& factory, std::size_t modelErrors, const ReplayLog* replay)
      : factory_(factory), replay_(replay), slots_(factory.experiment().filters.size() + 1),
        entries_(std::make_unique<Entry[]>(modelErrors * slots_)) {}

  /// For run `spec`: its model error on the model its filter runs on.
  const GroundTruth& get(const RunSpec& spec) {
    const int slot = factory_.modelSlot(spec.filter);
    Entry& entry = entries_[static_cast<std::size_t>(spec.modelError) * slots_ + static_cast<std::size_t>(slot)];
    std::lock_guard lock(entry.mutex);
    if (!entry.made) make(entry, spec);
    if (entry.error) std::rethrow_exception(entry.error);
    return entry.value;
  }

private:
  struct Entry {
    std::mutex mutex;
    bool made = false;
    GroundTruth value;
    std::exception_ptr error;
  };

  /// Makes the entry of `spec`. An error is kept and given to every run that needs the entry,
  /// but for a lack of memory: that leaves the entry unmade, for a run retried alone to make.
  void make(Entry& entry, const RunSpec& spec) const {
    try {
      entry.value = groundTruth(spec);
    } catch (const std::bad_alloc&) {
      throw;
    } catch (...) {
      entry.error = std::current_exception();
    }
    entry.made = true;
  }

  GroundTruth groundTruth(const RunSpec& spec) const {
    const auto& e = factory_.experiment();
    const auto bad = factory_.filterModel(spec.modelError, spec.filter);
    if (replay_ == nullptr) {
      const auto truth = factory_.truthModel();
      return simulateGroundTruth(*truth, *bad, e.duration, e.dt, e.truthFormulation);
    }
    GroundTruth g;
    g.dt = e.dt;
    g.uncorrected = simulateAsGroundTruth(*bad, e.duration, e.dt, e.truthFormulation);
    if (replay_->hasTruth) {
      g.truth = replay_->truth;
    } else {  // nothing to score against: NaN, so no figure can pass for one
      g.truth.q = Eigen::MatrixXd::Constant(g.uncorrected.q.rows(), g.uncorrected.q.cols(), std::nan(""));
      g.truth.qp = g.truth.q;
      g.truth.qpp = g.truth.q;
    }
    g.truth.t = g.uncorrected.t;
    return g;
  }

  const StudyFactory& factory_;
  const ReplayLog* replay_;
  std::size_t slots_;
  std::unique_ptr<Entry[]> entries_;
};

}  // namespace execution_detail
using execution_detail::GroundTruthCache;
namespace {

/// Sums of squared output errors and the steps they cover, per output.
struct OutputSums {
  Eigen::VectorXd filter, uncorrected;
  Eigen::VectorXi filterSteps, uncorrectedSteps;
  explicit OutputSums(Eigen::Index p)
      : filter(Eigen::VectorXd::Zero(p)), uncorrected(Eigen::VectorXd::Zero(p)),
        filterSteps(Eigen::VectorXi::Zero(p)), uncorrectedSteps(Eigen::VectorXi::Zero(p)) {}
  void add(const Eigen::VectorXd& error, Eigen::VectorXd& sum, Eigen::VectorXi& count) {
    for (Eigen::Index j = 0; j < error.size(); ++j)
      if (std::isfinite(error[j])) {
        sum[j] += error[j] * error[j];
        ++count[j];
      }
  }
};

/// RMSE of the model outputs (see RunResult::outputsRmse), outside the timed steps: over the
/// steps before a divergence that have a true value.
void outputFigures(const Model& bad, const OutputTruth& reference, const GroundTruth& g, const EstimationResult& est,
                   RunResult& r) {
  r.outputNames = bad.outputNames();
  const auto p = static_cast<Eigen::Index>(r.outputNames.size());
  r.outputsRmse.assign(r.outputNames.size(), std::nan(""));
  r.outputsUncorrectedRmse = r.outputsRmse;
  if (p == 0 || !reference.any()) return;
  const Eigen::Index steps = g.steps();
  const Eigen::Index completed = est.q.rows() - 1;
  const Eigen::Index simulated = g.uncorrected.q.rows() - 1;
  Eigen::VectorXd yTrue(p), y(p);
  OutputSums sums(p);
  for (Eigen::Index i = 1; i <= steps; ++i) {
    const double t = g.truth.t[static_cast<std::size_t>(i)];
    reference.at(i, yTrue);
    if (i <= simulated) {
      bad.outputs(g.uncorrected.q.row(i).transpose(), g.uncorrected.qp.row(i).transpose(),
                  g.uncorrected.qpp.row(i).transpose(), t, y);
      sums.add(y - yTrue, sums.uncorrected, sums.uncorrectedSteps);
    }
    if (i > completed) continue;
    bad.outputs(est.q.row(i).transpose(), est.qp.row(i).transpose(), est.qpp.row(i).transpose(), t, y);
    sums.add(y - yTrue, sums.filter, sums.filterSteps);
  }
  for (Eigen::Index j = 0; j < p; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    if (sums.filterSteps[j] > 0) r.outputsRmse[jj] = std::sqrt(sums.filter[j] / sums.filterSteps[j]);
    if (sums.uncorrectedSteps[j] > 0)
      r.outputsUncorrectedRmse[jj] = std::sqrt(sums.uncorrected[j] / sums.uncorrectedSteps[j]);
  }
}

DofFigures figures(const DofErrors& e) {
  DofFigures out;
  out.position = e.meanPosition();
  out.velocity = e.meanVelocity();
  out.acceleration = e.meanAcceleration();
  out.positionPerDof.assign(e.position.data(), e.position.data() + e.position.size());
  out.velocityPerDof.assign(e.velocity.data(), e.velocity.data() + e.velocity.size());
  out.accelerationPerDof.assign(e.acceleration.data(), e.acceleration.data() + e.acceleration.size());
  return out;
}

RunResult labelled(const Experiment& e, const StudyFactory& factory, const RunSpec& spec) {
  RunResult r;
  r.spec = spec;
  const auto& filter = e.filters[static_cast<std::size_t>(spec.filter)];
  r.model = factory.modelPlugin(spec.filter);
  r.sensorSet = e.sensorSets[static_cast<std::size_t>(spec.sensorSet)].name;
  r.filter = filter.name;
  r.filterPlugin = filter.plugin;
  r.modelError = e.modelErrors[static_cast<std::size_t>(spec.modelError)].name;
  r.tuned = factory.tuned(spec.filter, spec.sensorSet);
  r.dt = e.dt;
  r.steps = static_cast<long long>(e.steps());
  return r;
}

/// One execution of the protocol for `spec`, with fresh objects. With `labels`, the DOF names
/// and the model outputs' RMSE are filled in (outside the timed steps); with `outputsOut`, the
/// outputs' history (keepHistory).
EstimationResult execute(const StudyFactory& factory, GroundTruthCache& cache, const ReplayLog* replay,
                         const RunSpec& spec, int timingRepetitions, bool keepHistory,
                         const GroundTruth** truthOut, RunResult* labels, OutputHistory* outputsOut = nullptr) {
  const GroundTruth& groundTruth = cache.get(spec);
  if (truthOut != nullptr) *truthOut = &groundTruth;
  const auto truth = factory.truthModel();
  std::vector<Measurement> synthesized;
  if (replay == nullptr) {
    const auto truthSensors = factory.sensors(*truth, spec.sensorSet, StudyFactory::Side::truth);
    synthesized = synthesizeMeasurements(truthSensors, groundTruth, spec.seed);
  }
  const auto& measurements = replay == nullptr ? synthesized : replay->readings[static_cast<std::size_t>(spec.sensorSet)];
  const auto bad = factory.filterModel(spec.modelError, spec.filter);
  const auto filterSensors = factory.sensors(*bad, spec.sensorSet, StudyFactory::Side::filter);
  const auto setup = factory.filterSetup(*bad, filterSensors, spec.filter, spec.sensorSet);
  const bool outputs = labels != nullptr && !bad->outputNames().empty();
  if (labels != nullptr) {
    const auto names = bad->coordinateNames();
    labels->dofNames.clear();
    labels->dofIndices = bad->independentIndices();
    for (const int c : labels->dofIndices) labels->dofNames.push_back(names[static_cast<std::size_t>(c)]);
  }
  EstimationOptions options;
  options.timingRepetitions = timingRepetitions;
  options.keepHistory = keepHistory || outputs;  // the estimates are recorded anyway; this only keeps them
  std::optional<OutputStdRecorder> recorder;
  if (keepHistory && outputsOut != nullptr && !bad->outputNames().empty()) {
    recorder.emplace(*bad, groundTruth.steps());
    options.onRecordedStep = [&](Eigen::Index step, const Filter& filter) { recorder->record(step, filter); };
  }
  auto result = runEstimation([&] { return factory.filter(spec.filter); }, setup, groundTruth, measurements, options);
  const OutputTruth reference(*bad, *truth, groundTruth, replay);
  if (outputs) outputFigures(*bad, reference, groundTruth, result, *labels);
  if (recorder) *outputsOut = outputHistory(*bad, reference, result, recorder->std(), factory.experiment().dt);
  return result;
}

void parallelFor(std::size_t count, int jobs, const std::atomic<bool>* cancel,
                 const std::function<void(std::size_t)>& body) {
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (;;) {
      if (cancel != nullptr && cancel->load()) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= count) return;
      body(i);
    }
  };
  const std::size_t threads = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, jobs)), count);
  if (threads <= 1) {
    worker();
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(threads);
  startThreads(pool, threads, worker);
  if (pool.empty()) worker();  // not even one thread: the runs go on in this one
  for (auto& thread : pool) thread.join();
}

bool cancelled(const StudyOptions& options) { return options.cancel != nullptr && options.cancel->load(); }

/// A study is complete when every run is done and, if timed, every ok run has its cost.
void markIncomplete(StudyResult& study, bool timed) {
  for (auto& r : study.runs) {
    if (!r.done) {
      study.complete = false;
    } else if (timed && r.status == RunStatus::ok && !r.usPerStep) {
      study.complete = false;
      if (r.message.empty()) r.message = "not timed: the study was interrupted";
    }
  }
}

bool sameFigures(const DofFigures& a, const DofFigures& b) {
  return a.positionPerDof == b.positionPerDof && a.velocityPerDof == b.velocityPerDof &&
         a.accelerationPerDof == b.accelerationPerDof;
}

/// The two passes of a study for one run, on the session's shared objects.
struct RunPasses {
  const Experiment& e;
  const StudyFactory& factory;
  GroundTruthCache& cache;
  const ReplayLog* log;
  const StudyOptions& options;
  bool scored, timedInline, concurrent;
  int timingRepetitions;

  /// Pass 1: the run's accuracy figures (and cost, when timed inline) into `r`, or its failure.
  /// Returns true if it failed for want of memory.
  bool accuracy(RunResult& r) const {
    try {
      measure(r);
      return false;
    } catch (const std::exception& error) {
      const bool outOfMemory = dynamic_cast<const std::bad_alloc*>(&error) != nullptr;
      failed(r, outOfMemory ? "out of memory while running '" + r.filter + "' on '" + r.sensorSet + "' (" +
                                  error.what() + ")"
                            : error.what());
      return outOfMemory;
    } catch (...) {
      failed(r, "an exception that is not a std::exception");
      return false;
    }
  }

  /// Pass 2: the cost of an ok run, run again with nothing else running; a timing pass that
  /// fails or gives other figures leaves a warning.
  void cost(RunResult& r) const {
    try {
      const auto result = execute(factory, cache, log, r.spec, e.timingRepetitions, false, nullptr, nullptr);
      r.usPerStep = result.microsecondsPerStep;
      r.realTimeFactor = result.realTimeFactor;
      r.timingRepetitions = e.timingRepetitions;
      if (result.diverged || (r.rmse && !sameFigures(figures(result.filter), *r.rmse)))
        r.message = "warning: the timing pass gave other figures than the accuracy pass (not deterministic)";
    } catch (const std::exception& error) {
      r.message = std::string("warning: the timing pass failed: ") + error.what();
    }
  }

private:
  void measure(RunResult& r) const {
    const bool history = options.wantsHistory && options.wantsHistory(r.spec);
    const GroundTruth* groundTruth = nullptr;
    OutputHistory outputHistory;
    const auto result = execute(factory, cache, log, r.spec, timedInline ? timingRepetitions : 1, history,
                                &groundTruth, &r, &outputHistory);
    r.scored = scored;
    if (scored) {
      r.rmse = figures(result.filter);
      r.uncorrectedRmse = figures(result.uncorrected);
      r.neesMean = result.neesMean;
    }
    r.neesDimension = result.neesDimension;
    if (std::isfinite(result.nisMean)) {
      r.nisMean = result.nisMean;
      r.nisChannels = result.nisChannelsMean;
    }
    r.health = result.health;
    if (result.diverged) {
      r.status = RunStatus::diverged;
      r.divergedAtStep = static_cast<long long>(result.divergedAtStep);
      r.message = result.message;
    } else if (timedInline && options.timed) {
      r.usPerStep = result.microsecondsPerStep;
      r.realTimeFactor = result.realTimeFactor;
      r.timingRepetitions = e.timingRepetitions;
      r.timedConcurrently = concurrent;
    }
    if (history && options.onHistory) options.onHistory(r, *groundTruth, result, outputHistory);
  }

  static void failed(RunResult& r, const std::string& message) {
    r.status = RunStatus::failed;
    r.message = message;
    r.rmse.reset();
    r.uncorrectedRmse.reset();
    r.neesMean.reset();
    r.nisMean.reset();
  }
};

}  // namespace

struct StudySession::State {
  const Experiment& e;
  StudyFactory factory;
  std::optional<ReplayLog> replay;
  std::unique_ptr<GroundTruthCache> cache;
  State(const Experiment& experiment, bool referenceTuning) : e(experiment), factory(experiment, referenceTuning) {
    if (e.log.enabled) {
      const auto truth = factory.truthModel();
      const auto bad = factory.filterModel(0);
      replay = readReplayLog(factory, *truth, *bad);
    }
    cache = std::make_unique<GroundTruthCache>(factory, e.modelErrors.size(), replay ? &*replay : nullptr);
  }
};

StudySession::StudySession(const Experiment& experiment, bool referenceTuning)
    : state_(std::make_unique<State>(experiment, referenceTuning)) {}
StudySession::~StudySession() = default;

StudyResult runStudy(const Experiment& e, const std::vector<RunSpec>& specs, const StudyOptions& options) {
  StudySession session(e, options.referenceTuning);
  return session.run(specs, options);
}

StudyResult StudySession::run(const std::vector<RunSpec>& specs, const StudyOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Experiment& e = state_->e;
  const StudyFactory& factory = state_->factory;
  const ReplayLog* log = state_->replay ? &*state_->replay : nullptr;
  const bool scored = log == nullptr || log->hasTruth;
  GroundTruthCache& cache = *state_->cache;
  StudyResult study;
  study.jobs = std::max(1, options.jobs);
  const bool timedInline = study.jobs == 1 || options.parallelTiming || !options.timed;
  const bool concurrent = options.parallelTiming && study.jobs > 1 && specs.size() > 1;
  study.timingMode = !options.timed ? "none" : concurrent ? "parallel" : "sequential";
  const int timingRepetitions = options.timed ? e.timingRepetitions : 1;
  study.runs.reserve(specs.size());
  for (const auto& spec : specs) study.runs.push_back(labelled(e, factory, spec));

  std::mutex progressMutex;
  std::size_t finished = 0;
  const auto report = [&](const std::string& pass, std::size_t total, const RunResult& r) {
    std::lock_guard lock(progressMutex);
    ++finished;
    if (options.progress) options.progress(pass, finished, total, r);
  };

  // Pass 1: accuracy (and cost, when timed inline). A run that ran out of memory beside others
  // may fit alone (the other runs' memory and the threads' stacks freed): it runs again after
  // the pool, by itself, and only that second attempt counts.
  const RunPasses passes{e, factory, cache, log, options, scored, timedInline, concurrent, timingRepetitions};
  const auto accuracyPass = timedInline && options.timed ? "accuracy+timing" : "accuracy";
  std::vector<char> retryAlone(specs.size(), 0);
  parallelFor(specs.size(), study.jobs, options.cancel, [&](std::size_t i) {
    RunResult& r = study.runs[i];
    if (passes.accuracy(r) && study.jobs > 1) {
      retryAlone[i] = 1;
      return;
    }
    r.done = true;
    report(accuracyPass, specs.size(), r);
  });
  for (std::size_t i = 0; i < specs.size(); ++i) {
    if (retryAlone[i] == 0 || cancelled(options)) continue;
    RunResult& r = study.runs[i];
    r = labelled(e, factory, r.spec);
    passes.accuracy(r);
    r.done = true;
    report(accuracyPass, specs.size(), r);
  }

  // Pass 2: cost, one run at a time, nothing else running.
  if (!timedInline) {
    std::vector<std::size_t> toTime;
    for (std::size_t i = 0; i < study.runs.size(); ++i)
      if (study.runs[i].done && study.runs[i].status == RunStatus::ok) toTime.push_back(i);
    finished = 0;
    for (const std::size_t i : toTime) {
      if (cancelled(options)) break;
      passes.cost(study.runs[i]);
      report("timing", toTime.size(), study.runs[i]);
    }
  }
  markIncomplete(study, options.timed);
  study.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return study;
}

}  // namespace mbobs::runner

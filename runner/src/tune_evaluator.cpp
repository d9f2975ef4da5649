// One parameter vector of `mbobs tune` → its objective: the values written into a copy of the
// experiment (an override of the filter on the set, with the sensors' std_scale), the runs carried
// out by a StudySession that keeps the ground truth, and the per-run scores reduced in the
// order of the runs, so that the figure does not depend on the number of threads.
#include <algorithm>
#include <cmath>

#include "mbobs/runner/tuning.hpp"

namespace mbobs::runner {

struct TuneEvaluator::State {
  Experiment experiment;
  TunePlan plan;
  int jobs;
  const std::atomic<bool>* cancel;
  StudySession session;
  State(const Experiment& e, const TunePlan& p, int j, const std::atomic<bool>* c)
      : experiment(e), plan(p), jobs(j), cancel(c), session(experiment, false) {}
};

TuneEvaluator::TuneEvaluator(const Experiment& experiment, const TunePlan& plan, int jobs,
                             const std::atomic<bool>* cancel)
    : state_(std::make_unique<State>(experiment, plan, jobs, cancel)) {}
TuneEvaluator::~TuneEvaluator() = default;

TuningOverride TuneEvaluator::overrideOf(const std::vector<double>& values, const TuningOverride* base) const {
  const TunePlan& plan = state_->plan;
  const auto& set = state_->experiment.sensorSets[static_cast<std::size_t>(plan.sensorSet)];
  TuningOverride out = base != nullptr ? *base : plan.start;
  out.sensorSets = {set.name};
  out.path = state_->experiment.filters[static_cast<std::size_t>(plan.filter)].path + "/overrides/tuned";
  for (std::size_t i = 0; i < values.size(); ++i) {
    const int k = plan.parameters[i].sensor;
    if (k < 0) out.parameters[plan.parameters[i].key] = values[i];
    else out.stdScale[set.sensors[static_cast<std::size_t>(k)].label] = {values[i]};
  }
  return out;
}

nlohmann::json TuneEvaluator::sensorsJson(const std::vector<double>& values) const {
  nlohmann::json out = nlohmann::json::object();
  const auto& set = state_->experiment.sensorSets[static_cast<std::size_t>(state_->plan.sensorSet)];
  for (std::size_t i = 0; i < values.size(); ++i) {
    const int k = state_->plan.parameters[i].sensor;
    if (k >= 0) out[set.sensors[static_cast<std::size_t>(k)].label] = {{"std_scale", values[i]}};
  }
  return out;
}

namespace {

/// The objective of one finished run that did not fail; NaN where the run lacks what it needs.
double score(const TuneObjective& objective, const RunResult& r) {
  switch (objective.kind) {
    case TuneObjective::Kind::rmse: return r.rmse ? r.rmse->position : std::nan("");
    case TuneObjective::Kind::weighted:
      return r.rmse ? objective.weights[0] * r.rmse->position + objective.weights[1] * r.rmse->velocity +
                          objective.weights[2] * r.rmse->acceleration
                    : std::nan("");
    case TuneObjective::Kind::output:
      for (std::size_t j = 0; j < r.outputNames.size(); ++j)
        if (r.outputNames[j] == objective.output) return r.outputsRmse[j];
      return std::nan("");
    case TuneObjective::Kind::nees:
      return r.neesMean && r.neesDimension > 0 ? std::abs(std::log(*r.neesMean / r.neesDimension)) : std::nan("");
    case TuneObjective::Kind::nis:
      return r.nisMean && r.nisChannels > 0.0 ? std::abs(std::log(*r.nisMean / r.nisChannels)) : std::nan("");
  }
  return std::nan("");
}

}  // namespace

TuneEvaluation TuneEvaluator::evaluate(const std::vector<double>& values, const std::vector<RunSpec>& runs,
                                       const TuningOverride* base) {
  State& s = *state_;
  s.experiment.filters[static_cast<std::size_t>(s.plan.filter)].overrides = {overrideOf(values, base)};

  StudyOptions options;
  options.jobs = s.jobs;
  options.timed = false;
  options.cancel = s.cancel;
  const StudyResult study = s.session.run(runs, options);

  TuneEvaluation out;
  out.values = values;
  out.runs = static_cast<int>(runs.size());
  double sum = 0.0;
  int scored = 0;
  for (const auto& r : study.runs) {  // in the order of `runs`, whatever the threads did
    if (!r.done) {
      out.complete = false;
      continue;
    }
    const double value = r.status == RunStatus::ok ? score(s.plan.options.objective, r) : std::nan("");
    out.perRun.push_back(value);
    if (r.status != RunStatus::ok) {
      ++out.failed;
    } else if (!std::isfinite(value)) {
      ++out.undefined;
    } else {
      sum += value;
      ++scored;
    }
  }
  out.mean = scored > 0 ? sum / scored : std::nan("");
  const int bad = out.failed + out.undefined;
  out.objective = (scored > 0 ? out.mean : 0.0) + kTuneFailurePenalty * bad / std::max(1, out.runs);
  return out;
}

}  // namespace mbobs::runner

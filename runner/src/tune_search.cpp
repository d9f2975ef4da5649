// The search of `mbobs tune` with NLopt, on x = log10(value) of every searched parameter:
// noise intensities span decades, and a log scale makes a step of the search a ratio.
//  - global: CRS2 with local mutation (controlled random search, Kaelo & Ali 2006), seeded, so
//    that a given seed and budget give the same points; it needs no gradient and tolerates the
//    plateaus of the failure penalty, where a model-based local method would stall;
//  - local: Subplex (Rowan 1990, Nelder-Mead on subspaces) from the best point found, robust to
//    the objective's kinks (a run that starts to diverge) where BOBYQA's quadratic models are not.
// Every evaluation is counted against the budget; a point NLopt asks for again is not re-run.
#include <algorithm>
#include <cmath>
#include <exception>
#include <map>

#include <nlopt.hpp>

#include "mbobs/error.hpp"
#include "mbobs/runner/tuning.hpp"

namespace mbobs::runner {
namespace {

/// The share of the budget (after the start) given to the global phase.
constexpr double kGlobalShare = 0.6;
/// Subplex stops when a step moves every log10 value by less than this (decades).
constexpr double kLocalTolerance = 1e-3;

class Search {
public:
  Search(TuneEvaluator& evaluator, const TunePlan& plan, const std::function<void(const TuneSearchResult&)>& progress,
         const std::atomic<bool>* cancel)
      : evaluator_(evaluator), plan_(plan), progress_(progress), cancel_(cancel) {}

  TuneSearchResult run() {
    std::vector<double> start, given;
    for (const auto& p : plan_.parameters) {
      start.push_back(std::log10(p.searchStart));
      given.push_back(p.start);
    }
    phase_ = "start";
    try {
      const bool clamped = std::any_of(plan_.parameters.begin(), plan_.parameters.end(),
                                       [](const TuneParameter& p) { return p.clamped; });
      evaluateValues(given, start, !clamped);
    } catch (const nlopt::forced_stop&) {  // interrupted during the start's runs
      result_.complete = false;
      return result_;
    }
    requireDefined();
    const int n = static_cast<int>(start.size());
    const auto budget = static_cast<std::size_t>(plan_.options.budget);
    const std::size_t global = 1 + static_cast<std::size_t>(kGlobalShare * static_cast<double>(budget - 1));
    if (!stopped() && result_.history.size() < budget) {
      phase_ = "global";
      nlopt::srand(plan_.options.searchSeed);
      nlopt::opt opt(nlopt::GN_CRS2_LM, static_cast<unsigned>(n));
      limit_ = global;
      optimize(opt, start);
    }
    if (!stopped() && result_.history.size() < budget) {
      phase_ = "local";
      nlopt::opt opt(nlopt::LN_SBPLX, static_cast<unsigned>(n));
      opt.set_xtol_abs(kLocalTolerance);
      std::vector<double> step;
      for (const auto& p : plan_.parameters) step.push_back(0.1 * (std::log10(p.upper) - std::log10(p.lower)));
      opt.set_initial_step(step);
      limit_ = budget;
      optimize(opt, best());
    }
    result_.complete = !stopped();
    return result_;
  }

private:
  std::vector<double> best() const {
    std::vector<double> x;
    for (const double v : result_.history[result_.best].evaluation.values) x.push_back(std::log10(v));
    return x;
  }

  bool stopped() const { return interrupted_ || (cancel_ != nullptr && cancel_->load()); }

  void optimize(nlopt::opt& opt, std::vector<double> x) {
    std::vector<double> lower, upper;
    for (const auto& p : plan_.parameters) {
      lower.push_back(std::log10(p.lower));
      upper.push_back(std::log10(p.upper));
    }
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    // NLopt's own count includes the points answered from memory; ours stops it (forced stop).
    opt.set_maxeval(static_cast<int>(4 * plan_.options.budget + 100));
    opt.set_min_objective(
        [](const std::vector<double>& point, std::vector<double>&, void* self) {
          return static_cast<Search*>(self)->callback(point);
        },
        this);
    double value = 0.0;
    try {
      opt.optimize(x, value);
    } catch (const nlopt::forced_stop&) {
    } catch (const nlopt::roundoff_limited&) {  // converged as far as doubles tell
    }
    if (error_) std::rethrow_exception(error_);
  }

  double callback(const std::vector<double>& x) {
    if (const auto known = memory_.find(x); known != memory_.end()) return known->second;
    if (stopped() || result_.history.size() >= limit_) throw nlopt::forced_stop();
    try {
      return objective(x);
    } catch (const nlopt::forced_stop&) {  // interrupted: nothing to report
      throw;
    } catch (...) {
      error_ = std::current_exception();
      throw nlopt::forced_stop();
    }
  }

  double objective(const std::vector<double>& x) {
    std::vector<double> values;
    for (const double v : x) values.push_back(std::pow(10.0, v));
    return evaluateValues(values, x, true);
  }

  /// Evaluates `values`; with `remember`, the answer of the search's point x (log10 of them).
  double evaluateValues(const std::vector<double>& values, const std::vector<double>& x, bool remember) {
    TuneHistoryPoint point;
    point.evaluation = evaluator_.evaluate(values, plan_.tuningRuns);
    point.phase = phase_;
    if (!point.evaluation.complete) {  // interrupted inside: not a figure, the search stops
      interrupted_ = true;
      throw nlopt::forced_stop();
    }
    const bool first = result_.history.empty();
    if (first || point.evaluation.objective < result_.history[result_.best].evaluation.objective)
      result_.best = result_.history.size();
    result_.history.push_back(point);
    result_.history.back().bestSoFar = result_.history[result_.best].evaluation.objective;
    if (remember) memory_[x] = point.evaluation.objective;
    if (progress_) progress_(result_);
    return point.evaluation.objective;
  }

  /// The start's runs must give the objective a value (truth the input lacks, a filter without
  /// NIS): otherwise every point would score as a failure.
  void requireDefined() const {
    if (result_.history.empty()) return;
    const auto& e = result_.history.front().evaluation;
    if (e.undefined == 0) return;
    const std::string name = plan_.options.objective.name();
    std::string why = "the runs give no value of it";
    switch (plan_.options.objective.kind) {
      case TuneObjective::Kind::nis: why = "the filter reports no NIS (Filter::lastNis)"; break;
      case TuneObjective::Kind::nees: why = "the input lacks the truth of every state"; break;
      case TuneObjective::Kind::output: why = "the input has no reference of that output at any instant"; break;
      default: why = "the input lacks the truth of every DOF at every step"; break;
    }
    throw InputError("--objective " + name + ": " + why + " (" + std::to_string(e.undefined) + " of " +
                     std::to_string(e.runs) + " runs at the starting parameters)");
  }

  TuneEvaluator& evaluator_;
  const TunePlan& plan_;
  const std::function<void(const TuneSearchResult&)>& progress_;
  const std::atomic<bool>* cancel_;
  TuneSearchResult result_;
  std::map<std::vector<double>, double> memory_;
  std::string phase_;
  std::size_t limit_ = 0;
  bool interrupted_ = false;
  std::exception_ptr error_;
};

}  // namespace

TuneSearchResult searchTuning(TuneEvaluator& evaluator, const TunePlan& plan,
                              const std::function<void(const TuneSearchResult&)>& progress,
                              const std::atomic<bool>* cancel) {
  Search search(evaluator, plan, progress, cancel);
  return search.run();
}

}  // namespace mbobs::runner

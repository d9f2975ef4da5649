#include "mbobs/runner/tune_report.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mbobs/runner/plots.hpp"
#include "report_text.hpp"

namespace mbobs::runner {
namespace {

using report_text::fmt;
using report_text::md;

/// A figure of the JSON: null when not finite (JSON has no NaN).
nlohmann::json jsonNumber(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

nlohmann::json figures(const TuneEvaluation* e) {
  if (e == nullptr) return nullptr;
  nlohmann::json perRun = nlohmann::json::array();
  for (const double x : e->perRun) perRun.push_back(jsonNumber(x));
  return {{"objective", jsonNumber(e->objective)}, {"runs", e->runs}, {"failed", e->failed + e->undefined},
          {"per_run", perRun}};
}
nlohmann::json figures(const std::optional<TuneEvaluation>& e) { return figures(e ? &*e : nullptr); }

nlohmann::json seeds(const std::vector<RunSpec>& runs) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : runs)
    if (r.modelError == 0) out.push_back({{"repetition", r.repetition}, {"seed", r.seed}});
  return out;
}

const TuneEvaluation* startEvaluation(const TuneOutcome& o) {
  return o.search->history.empty() ? nullptr : &o.search->history.front().evaluation;
}
const TuneEvaluation* bestEvaluation(const TuneOutcome& o) {
  return o.search->history.empty() ? nullptr : &o.search->history[o.search->best].evaluation;
}

std::string value(double x) {
  std::ostringstream out;
  out.precision(4);
  out << x;
  return out.str();
}

/// "0.0185" or "0.0185 (1 of 3 runs failed)".
std::string cell(const TuneEvaluation* e) {
  if (e == nullptr) return "not run";
  const int bad = e->failed + e->undefined;
  double worst = 0.0;
  for (const double x : e->perRun)
    if (std::isfinite(x)) worst = std::max(worst, x);
  if (bad == 0) return value(e->objective) + (e->perRun.size() > 1 ? ", worst run " + value(worst) : std::string());
  return (std::isfinite(e->mean) ? value(e->mean) + " over the others" : std::string("no figure")) + " (" +
         std::to_string(bad) + " of " + std::to_string(e->runs) + " runs failed)";
}

/// tuned.json's "override": an entry of the filter's "overrides", ready to paste.
nlohmann::json overrideJson(const TuningOverride& o, const std::string& set, const nlohmann::json& parameters) {
  nlohmann::json out = {{"sensor_sets", {set}}, {"parameters", parameters}};
  if (!o.stdScale.empty()) out["std_scale"] = o.stdScaleJson();
  return out;
}

}  // namespace

nlohmann::json tunedJson(const TuneOutcome& o) {
  const auto& plan = *o.plan;
  const auto* before = startEvaluation(o);
  const auto* after = bestEvaluation(o);
  nlohmann::json objective = {
      {"name", plan.options.objective.name()},
      {"before", before ? jsonNumber(before->objective) : nullptr},
      {"after", after ? jsonNumber(after->objective) : nullptr},
      {"held_out_before", o.heldOutBefore ? jsonNumber(o.heldOutBefore->objective) : nullptr},
      {"held_out_after", o.heldOutAfter ? jsonNumber(o.heldOutAfter->objective) : nullptr},
      {"failure_penalty", kTuneFailurePenalty},
      {"runs", {{"before", figures(before)},
                {"after", figures(after)},
                {"held_out_before", figures(o.heldOutBefore)},
                {"held_out_after", figures(o.heldOutAfter)}}}};
  if (plan.overrideValues) {
    objective["held_out_override"] = o.heldOutOverride ? jsonNumber(o.heldOutOverride->objective) : nullptr;
    objective["runs"]["held_out_override"] = figures(o.heldOutOverride);
  }
  nlohmann::json searched = nlohmann::json::array();
  for (std::size_t i = 0; i < plan.parameters.size(); ++i) {
    const auto& p = plan.parameters[i];
    searched.push_back({{"key", p.key}, {"lower", p.lower}, {"upper", p.upper}, {"start", p.start},
                        {"search_start", p.searchStart}, {"found", o.found.empty() ? p.start : o.found[i]}});
    if (plan.overrideValues) searched.back()["override"] = jsonNumber((*plan.overrideValues)[i]);
  }
  const auto& set = o.experiment->sensorSets[static_cast<std::size_t>(plan.sensorSet)];
  nlohmann::json out = {
      {"experiment", o.experiment->name},
      {"filter", o.experiment->filters[static_cast<std::size_t>(plan.filter)].name},
      {"plugin", o.experiment->filters[static_cast<std::size_t>(plan.filter)].plugin},
      {"sensor_set", set.name},
      {"complete", o.complete},
      {"override", overrideJson(o.foundOverride, set.name, o.parameters)},
      {"parameters", o.parameters},
      {"objective", objective},
      {"searched", searched},
      {"evaluations", o.search->history.size()},
      {"budget", plan.options.budget},
      {"search", {{"global", "NLOPT_GN_CRS2_LM"}, {"local", "NLOPT_LN_SBPLX"}, {"scale", "log10"},
                  {"seed", plan.options.searchSeed}}},
      {"seeds", {{"rule", "repetition r: SplitMix64(SplitMix64(experiment seed) + r); tuning r = 0 .. R-1, "
                          "held out r = R .. R+H-1"},
                 {"experiment_seed", o.experiment->seed},
                 {"model_errors", o.experiment->modelErrors.size()},
                 {"tuning", seeds(plan.tuningRuns)},
                 {"held_out", seeds(plan.heldOutRuns)}}},
      {"reference_tuning", plan.options.referenceTuning},
      {"notes", o.notes}};  // no thread count or time: the same bits at any --jobs (manifest.json has them)
  if (!o.sensors.empty()) out["sensors"] = o.sensors;
  return out;
}

std::string convergenceData(const TuneSearchResult& search) {
  std::ostringstream out;
  out.precision(17);
  out << "# evaluation objective best_so_far failed_runs phase\n";
  for (std::size_t i = 0; i < search.history.size(); ++i) {
    const auto& h = search.history[i];
    out << i + 1 << ' ' << h.evaluation.objective << ' ' << h.bestSoFar << ' '
        << h.evaluation.failed + h.evaluation.undefined << ' ' << h.phase << '\n';
  }
  return out.str();
}

std::string convergenceScript(const TuneOutcome& o, const std::string& data, const std::string& png) {
  const auto& plan = *o.plan;
  const std::string title = o.experiment->filters[static_cast<std::size_t>(plan.filter)].name + " on " +
                            o.experiment->sensorSets[static_cast<std::size_t>(plan.sensorSet)].name + ": " +
                            plan.options.objective.name();
  std::ostringstream s;
  s << "set terminal pngcairo size 1000,600 noenhanced font ',10'\n"
    << "set output " << gnuplotString(png) << "\n"
    << "set title " << gnuplotString(title) << "\n"
    << "set xlabel 'evaluation'\nset ylabel " << gnuplotString(plan.options.objective.name() + " (log scale)") << "\n"
    << "set logscale y\nset grid\nset key outside top center horizontal\n";
  // The evaluations with a failed run carry the penalty, decades above the others: drawn at the
  // top edge of the range of the others, so that the range shows the figures that count.
  double lo = HUGE_VAL, hi = 0.0;
  for (const auto& h : o.search->history)
    if (h.evaluation.failed + h.evaluation.undefined == 0 && h.evaluation.objective > 0.0) {
      lo = std::min(lo, h.evaluation.objective);
      hi = std::max(hi, h.evaluation.objective);
    }
  const bool ranged = hi > 0.0;
  const double top = ranged ? hi * 2.0 : kTuneFailurePenalty;
  if (ranged) s << "set yrange [" << lo / 1.5 << ":" << top * 1.5 << "]\n";
  s << "plot " << gnuplotString(data) << " using 1:($4 == 0 ? $2 : 1/0) with points pt 7 ps 0.6 lc rgb '#1f77b4' "
    << "title 'evaluation', \\\n     " << gnuplotString(data) << " using 1:($4 > 0 ? " << top
    << " : 1/0) with points pt 2 ps 0.8 lc rgb '#d62728' title 'a run failed (penalty, drawn at the top)', \\\n     "
    << gnuplotString(data) << " using 1:($3 < " << top * 1.5 << " ? $3 : " << top
    << ") with steps lw 2 lc rgb '#2ca02c' title 'best so far'\n";
  return s.str();
}

std::string tuneReportMarkdown(const TuneOutcome& o, const std::string& plot) {
  const auto& plan = *o.plan;
  const auto& e = *o.experiment;
  const std::string filter = e.filters[static_cast<std::size_t>(plan.filter)].name;
  const std::string set = e.sensorSets[static_cast<std::size_t>(plan.sensorSet)].name;
  std::ostringstream out;
  out << "# Tuning of " << md(filter) << " on " << md(set) << " (" << md(e.name) << ")\n\n";
  if (!o.complete) out << "**INCOMPLETE**: interrupted; the best parameters found so far are written.\n\n";
  out << "Objective `" << md(plan.options.objective.name()) << "`, mean over " << plan.tuningRuns.size()
      << " tuning runs (" << e.modelErrors.size() << " model error(s) x " << plan.options.repetitions
      << " repetition(s)); " << o.search->history.size() << " of " << plan.options.budget
      << " evaluations; NLopt CRS2 (global, seed " << plan.options.searchSeed << ") then Subplex (local) on log10 of "
      << "each value. A run that diverges or fails adds " << fmt(kTuneFailurePenalty)
      << " times the fraction of failed runs.\n\n";
  out << "| parameters | " << (e.log.enabled ? "the log" : "tuning seeds") << " | held-out seeds |\n|---|---|---|\n";
  out << "| start" << (plan.options.referenceTuning ? " (the reference's tuning)" : "") << " | "
      << cell(startEvaluation(o)) << " | " << cell(o.heldOutBefore ? &*o.heldOutBefore : nullptr) << " |\n";
  out << "| tuned | " << cell(bestEvaluation(o)) << " | " << cell(o.heldOutAfter ? &*o.heldOutAfter : nullptr)
      << " |\n";
  if (plan.overrideValues)
    out << "| the experiment's override | - | " << cell(o.heldOutOverride ? &*o.heldOutOverride : nullptr) << " |\n";
  out << "\n| key | bounds | start | found" << (plan.overrideValues ? " | override" : "") << " |\n|---|---|---|---"
      << (plan.overrideValues ? "|---" : "") << "|\n";
  for (std::size_t i = 0; i < plan.parameters.size(); ++i) {
    const auto& p = plan.parameters[i];
    out << "| " << md(p.key) << " | " << value(p.lower) << " .. " << value(p.upper) << " | " << value(p.start)
        << (p.clamped ? " (searched from " + value(p.searchStart) + ")" : "") << " | " << (o.found.empty() ? std::string("-") : value(o.found[i]));
    if (plan.overrideValues) out << " | " << value((*plan.overrideValues)[i]);
    out << " |\n";
  }
  out << "\nThe override to paste into the experiment's filter entry is `override` in tuned.json.\n";
  if (!plot.empty())
    out << "\n## Convergence\n\n![objective against evaluations](" << plot
        << ")\n\nEach point is one evaluation (red: a run failed, so it carries the penalty); the line is the "
           "best so far. A line that still falls at the end asks for a larger budget.\n";
  if (!o.notes.empty()) {
    out << "\n## Notes\n\n";
    for (const auto& note : o.notes) out << "- " << md(note) << "\n";
  }
  return out.str();
}

}  // namespace mbobs::runner

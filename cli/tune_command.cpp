// `mbobs tune FILE.json --filter NAME --sensor-set SET --out DIR`: a filter's noise parameters
// searched to minimise an objective over the experiment's repetitions (runner/tuning.hpp,
// docs/tuning.md), then scored on held-out seeds. Writes tuned.json, report.md, the convergence
// plot and manifest.json into DIR, which appears complete or not at all (as `run`'s). Ctrl-C
// (SIGTERM, SIGHUP) stops the search, writes the best so far marked incomplete, exits 128 + N.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <unistd.h>

#include "commands.hpp"
#include "mbobs/error.hpp"
#include "mbobs/runner/experiment.hpp"
#include "mbobs/runner/instantiate.hpp"
#include "mbobs/runner/manifest.hpp"
#include "mbobs/runner/output_folder.hpp"
#include "mbobs/runner/plots.hpp"
#include "mbobs/runner/tune_report.hpp"
#include "mbobs/runner/tuning.hpp"
#include "mbobs/text.hpp"
#include "option_values.hpp"
#include "signal_watch.hpp"

namespace mbobs::cli {
namespace {

namespace fs = std::filesystem;
using namespace mbobs::runner;

struct TuneCommandOptions {
  std::string file, out, filter, sensorSet, params, objective = "rmse", seed = "1";
  std::vector<std::string> bounds;
  int budget = 100, repetitions = 0, heldOut = 10, jobs = 0;
  bool force = false, referenceTuning = false;
};

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

/// "KEY=LO:HI" → bounds; InputError naming --bounds otherwise.
TuneBounds parseBounds(const std::string& text) {
  const auto equals = text.find('=');
  const auto colon = text.find(':', equals == std::string::npos ? 0 : equals);
  const auto fail = [&] {
    throw InputError("--bounds: expected KEY=LO:HI (e.g. transition_noise_zpp=1e-4:10), got '" + text + "'");
  };
  if (equals == std::string::npos || equals == 0 || colon == std::string::npos) fail();
  TuneBounds b;
  b.key = text.substr(0, equals);
  const std::string lo = text.substr(equals + 1, colon - equals - 1), hi = text.substr(colon + 1);
  char* end = nullptr;
  b.lower = std::strtod(lo.c_str(), &end);
  if (lo.empty() || *end != '\0') fail();
  b.upper = std::strtod(hi.c_str(), &end);
  if (hi.empty() || *end != '\0') fail();
  return b;
}

TuneOptions tuneOptions(const TuneCommandOptions& o) {
  TuneOptions t;
  t.filter = o.filter;
  t.sensorSet = o.sensorSet;
  t.parameters = splitList(o.params);
  for (const auto& b : o.bounds) t.bounds.push_back(parseBounds(b));
  t.objective = TuneObjective::parse(o.objective, "--objective");
  t.budget = o.budget;
  t.repetitions = o.repetitions;
  t.heldOut = o.heldOut;
  t.searchSeed = parseSeed(o.seed, "--seed");
  t.referenceTuning = o.referenceTuning;
  return t;
}

/// One line redrawn on a terminal; otherwise one line per evaluation.
void printProgress(const TuneSearchResult& search, int budget, bool terminal) {
  const auto& last = search.history.back();
  const double best = last.bestSoFar;
  std::fprintf(stdout, "%s%-6s %zu/%d evaluations, last %.4g%s, best %.4g (evaluation %zu)%s", terminal ? "\r\033[K" : "",
               last.phase.c_str(), search.history.size(), budget, last.evaluation.objective,
               last.evaluation.failed + last.evaluation.undefined > 0 ? " (a run failed)" : "", best, search.best + 1,
               terminal ? "" : "\n");
  std::fflush(stdout);
}

/// The held-out figure of `values`, unless interrupted (then absent).
std::optional<TuneEvaluation> heldOut(TuneEvaluator& evaluator, const TunePlan& plan, const std::vector<double>& values,
                                      const std::atomic<bool>& interrupted, const TuningOverride* base = nullptr) {
  if (plan.heldOutRuns.empty() || interrupted.load()) return std::nullopt;
  auto e = evaluator.evaluate(values, plan.heldOutRuns, base);
  if (!e.complete) return std::nullopt;
  return e;
}

void writeOutputs(OutputFolder& folder, TuneOutcome& outcome, const ManifestInput& manifestInput, int jobs) {
  const auto replace = nlohmann::json::error_handler_t::replace;
  std::string plot;
  const std::string gnuplot = outcome.experiment->output.plots ? findGnuplot() : "";
  if (!outcome.search->history.empty()) {
    folder.write("convergence.dat", convergenceData(*outcome.search));
    if (!gnuplot.empty()) {
      folder.write("convergence.gp", convergenceScript(outcome, "convergence.dat", "convergence.png"));
      const auto errors = renderPlots(gnuplot, {(folder.staging() / "convergence.gp").string()},
                                      folder.staging().string(), jobs);
      if (errors.front().empty()) plot = "convergence.png";
      else outcome.notes.push_back("The convergence plot failed: " + errors.front());
    } else if (outcome.experiment->output.plots) {
      outcome.notes.push_back("No convergence plot: gnuplot was not found (Debian: apt-get install gnuplot-nox).");
    }
  }
  folder.write("tuned.json", tunedJson(outcome).dump(2, ' ', false, replace) + "\n");
  folder.write("report.md", tuneReportMarkdown(outcome, plot));
  nlohmann::json manifest = buildManifest(manifestInput);
  manifest["tune"] = {{"filter", outcome.experiment->filters[static_cast<std::size_t>(outcome.plan->filter)].name},
                      {"sensor_set", outcome.experiment->sensorSets[static_cast<std::size_t>(outcome.plan->sensorSet)].name},
                      {"objective", outcome.plan->options.objective.name()},
                      {"budget", outcome.plan->options.budget},
                      {"evaluations", outcome.search->history.size()},
                      {"search_seed", outcome.plan->options.searchSeed}};
  folder.write("manifest.json", manifest.dump(2, ' ', false, replace) + "\n");
}

std::vector<std::string> planNotes(const Experiment& e, const TunePlan& plan) {
  std::vector<std::string> notes;
  for (const auto& p : plan.parameters)
    if (p.clamped) {
      std::ostringstream text;
      text << p.key << ": the value in force (" << p.start << ") lies outside the bounds, or is 0: scored as it is, "
           << "searched from " << p.searchStart;
      notes.push_back(text.str());
    }
  if (e.log.enabled)
    notes.push_back("A recorded log is one realisation of the noise: one run per model error, no held-out seeds "
                    "(score the tuned values on another part of the drive).");
  else if (plan.heldOutRuns.empty())
    notes.push_back("No held-out check (--held-out 0).");
  return notes;
}

ManifestInput manifestInput(const Experiment& experiment, const ValidationSummary& objects, const TuneOutcome& outcome,
                            const TuneCommandOptions& o, const std::string& started) {
  ManifestInput manifest;
  manifest.experiment = &experiment;
  manifest.objects = &objects;
  manifest.command = commandLine();
  manifest.referenceTuning = o.referenceTuning;
  manifest.gridRuns = outcome.plan->tuningRuns.size() + outcome.plan->heldOutRuns.size();
  manifest.runsHere = outcome.search->history.size() * outcome.plan->tuningRuns.size();
  manifest.complete = outcome.complete;
  manifest.jobs = outcome.jobs;
  manifest.timing = "none";
  manifest.wallSeconds = outcome.wallSeconds;
  manifest.startedUtc = started;
  return manifest;
}

void printSummary(const TuneOutcome& outcome, const std::string& where) {
  const auto& search = *outcome.search;
  const auto figure = [](const std::optional<TuneEvaluation>& e) {
    std::ostringstream text;
    text.precision(4);
    if (e) text << e->objective;
    return e ? text.str() : std::string("n/a");
  };
  if (!search.history.empty())
    std::printf("%zu evaluations in %.1f s: objective %.4g -> %.4g on the tuning seeds, %s -> %s held out%s\n",
                search.history.size(), outcome.wallSeconds, search.history.front().evaluation.objective,
                search.history[search.best].evaluation.objective, figure(outcome.heldOutBefore).c_str(),
                figure(outcome.heldOutAfter).c_str(), outcome.complete ? "" : " (INCOMPLETE)");
  std::printf("  tuned     %s/tuned.json\n  report    %s/report.md\n  manifest  %s/manifest.json\n", where.c_str(),
              where.c_str(), where.c_str());
}

/// The found values and their held-out figures beside the start's (and the override's).
void scoreOutcome(TuneOutcome& outcome, TuneEvaluator& evaluator, const std::atomic<bool>& interrupted) {
  const auto& plan = *outcome.plan;
  const auto& search = *outcome.search;
  for (const auto& p : plan.parameters) outcome.start.push_back(p.start);
  outcome.found = search.history.empty() ? outcome.start : search.history[search.best].evaluation.values;
  outcome.foundOverride = evaluator.overrideOf(outcome.found);
  outcome.parameters = outcome.foundOverride.parameters;
  outcome.sensors = evaluator.sensorsJson(outcome.found);
  if (!search.complete) return;
  outcome.heldOutBefore = heldOut(evaluator, plan, outcome.start, interrupted);
  outcome.heldOutAfter = heldOut(evaluator, plan, outcome.found, interrupted);
  if (plan.overrideValues)
    outcome.heldOutOverride = heldOut(evaluator, plan, *plan.overrideValues, interrupted, &plan.handFound);
}

int tune(const TuneCommandOptions& o) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (o.jobs < 0) throw InputError("--jobs: expected a positive number of threads (0 or none: all cores)");
  const int jobs = o.jobs == 0 ? cores : o.jobs;
  const TuneOptions options = tuneOptions(o);
  const Experiment experiment = readExperimentFile(o.file);
  const ValidationSummary objects = validateObjects(experiment, o.referenceTuning);
  const TunePlan plan = planTuning(experiment, options);

  std::atomic<bool> interrupted{false};
  SignalWatch signals(&interrupted);
  OutputFolder folder(o.out, o.force);
  const StagingGuard staged(folder.staging());
  const std::string started = utcNow();
  const auto start = std::chrono::steady_clock::now();
  std::printf("tune '%s' on '%s' of study '%s': %zu parameter%s, objective %s, budget %d, %zu tuning run%s, "
              "%zu held-out, %d job%s\n",
              escapeControlBytes(experiment.filters[static_cast<std::size_t>(plan.filter)].name).c_str(),
              escapeControlBytes(experiment.sensorSets[static_cast<std::size_t>(plan.sensorSet)].name).c_str(),
              escapeControlBytes(experiment.name).c_str(), plan.parameters.size(), plan.parameters.size() == 1 ? "" : "s",
              escapeControlBytes(plan.options.objective.name()).c_str(), plan.options.budget, plan.tuningRuns.size(),
              plan.tuningRuns.size() == 1 ? "" : "s", plan.heldOutRuns.size(), jobs, jobs == 1 ? "" : "s");
  std::fflush(stdout);

  const bool terminal = ::isatty(STDOUT_FILENO) != 0;
  TuneEvaluator evaluator(experiment, plan, jobs, &interrupted);
  const TuneSearchResult search = searchTuning(
      evaluator, plan, [&](const TuneSearchResult& s) { printProgress(s, plan.options.budget, terminal); },
      &interrupted);
  if (terminal && !search.history.empty()) std::printf("\n");

  TuneOutcome outcome;
  outcome.experiment = &experiment;
  outcome.plan = &plan;
  outcome.search = &search;
  outcome.jobs = jobs;
  outcome.notes = planNotes(experiment, plan);
  scoreOutcome(outcome, evaluator, interrupted);
  const bool stopped = interrupted.load();
  outcome.complete = search.complete && !stopped;
  if (!outcome.complete) outcome.notes.push_back("Interrupted: the held-out check was not (fully) run.");
  outcome.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  writeOutputs(folder, outcome, manifestInput(experiment, objects, outcome, o, started), jobs);
  folder.commit();

  printSummary(outcome, folder.target().string());
  if (stopped) {
    std::fprintf(stderr, "mbobs: interrupted: wrote the best of %zu evaluations to %s, marked incomplete\n",
                 search.history.size(), folder.target().string().c_str());
    return kExitSignalBase + signals.signal();
  }
  return kExitOk;
}

}  // namespace

Command addTuneCommand(CLI::App& parent) {
  auto o = std::make_shared<TuneCommandOptions>();
  auto* app = parent.add_subcommand(
      "tune",
      "Search a filter's noise parameters (docs/tuning.md) that minimise an objective over the experiment's "
      "Monte Carlo repetitions of that filter on one sensor set, then score them on held-out seeds. Writes "
      "tuned.json (the override to paste), report.md, convergence.png and manifest.json into the output folder, "
      "which appears complete or not at all.");
  app->add_option("FILE", o->file, "Experiment file (JSON)")->required()->type_name("FILE.json");
  app->add_option("--filter", o->filter, "The filter to tune (its name in the experiment)")->required()->type_name("NAME");
  app->add_option("--sensor-set", o->sensorSet, "The sensor set it runs on")->required()->type_name("SET");
  app->add_option("--out", o->out, "Output folder; never replaced if it exists, unless --force")
      ->required()
      ->type_name("DIR");
  app->add_option("--params", o->params,
                  "Keys to search, comma-separated (default: every parameter the filter declares tunable; "
                  "std_scale:LABEL for a sensor's sigma scale)")
      ->type_name("KEY,...");
  app->add_option("--bounds", o->bounds, "Search bounds of a key (log scale, 0 < LO < HI); repeatable")
      ->type_name("KEY=LO:HI");
  app->add_option("--objective", o->objective,
                  "rmse (mean position RMSE of the DOFs, default), rmse:WP,WV,WA (weighted position, velocity, "
                  "acceleration RMSE), output:NAME (a model output's RMSE), nees or nis (|ln(mean / expected)|)")
      ->type_name("NAME");
  app->add_option("--budget", o->budget, "Evaluations (parameter vectors), the start included (default 100)")
      ->type_name("N");
  app->add_option("--repetitions", o->repetitions, "Tuning repetitions (default: the experiment's)")->type_name("N");
  app->add_option("--held-out", o->heldOut, "Repetitions on fresh seeds for the held-out check (default 10; 0: none)")
      ->type_name("N");
  app->add_option("--seed", o->seed, "Seed of the global search (default 1)")->type_name("N");
  app->add_option("--jobs,-j", o->jobs, "Runs at the same time (default: all cores); results do not depend on it")
      ->type_name("N");
  app->add_flag("--force", o->force, "Replace an existing output folder (only one that is empty or holds a manifest.json)");
  app->add_flag("--reference-tuning", o->referenceTuning,
                "Start from the filter's own parameters, not the set's override (the override is then scored on "
                "the held-out seeds beside the result)");
  app->footer(
      "Exit codes: 0 done, 1 a plugin failed, 2 bad input (nothing ran, or the output could not be written), "
      "128 + N stopped by signal N (130 Ctrl-C: the best so far is written, marked incomplete; a second signal "
      "stops at once and leaves nothing).");
  return {app, [o] { return tune(*o); }};
}

}  // namespace mbobs::cli

// `mbobs run FILE.json --out DIR`: a comparison study from an experiment file (docs/
// experiment-format.md): validated completely before anything runs, run on a thread pool,
// written into DIR as results.json, results.csv, report.md, plots and manifest.json. DIR
// appears complete or not at all, and an existing DIR is left alone unless --force.
// Ctrl-C (SIGTERM, SIGHUP) stops between runs, writes what finished (marked incomplete) and
// exits 128 + the signal (signal_watch.hpp).
#include <atomic>
#include <cctype>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include <CLI/CLI.hpp>
#include <unistd.h>

#include "commands.hpp"
#include "mbobs/text.hpp"
#include "signal_watch.hpp"
#include "mbobs/error.hpp"
#include "mbobs/runner/execution.hpp"
#include "mbobs/runner/experiment.hpp"
#include "mbobs/runner/grid.hpp"
#include "mbobs/runner/history.hpp"
#include "mbobs/runner/instantiate.hpp"
#include "mbobs/runner/manifest.hpp"
#include "mbobs/runner/output_folder.hpp"
#include "mbobs/runner/outputs.hpp"
#include "mbobs/runner/plots.hpp"
#include "mbobs/runner/progress.hpp"

namespace mbobs::cli {
namespace {

namespace fs = std::filesystem;
using namespace mbobs::runner;

struct RunOptions {
  std::string file;
  std::string out;
  bool force = false;
  int jobs = 0;
  std::string shard;
  bool parallelTiming = false;
  bool referenceTuning = false;
};

std::string defaultFolder(const std::string& name) {
  std::string out;
  for (const char c : name)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '-';
  return "results/" + (out.empty() ? std::string("study") : out);
}

/// The per-run history CSVs: where each goes (runs/ if the experiment keeps them, otherwise
/// .scratch/, for the plots alone) and which runs have one (written from the worker threads).
class HistoryFiles {
public:
  explicit HistoryFiles(const Experiment& experiment) : experiment_(experiment) {}
  std::string path(const RunSpec& spec) const {
    return (experiment_.output.historyCsv ? "runs/" : ".scratch/") + runFileStem(experiment_, spec) + ".csv";
  }
  void written(int runIndex) {
    std::lock_guard lock(mutex_);
    written_.insert(runIndex);
  }
  /// After the runs (no thread writes any more).
  bool has(int runIndex) const { return written_.count(runIndex) != 0; }

private:
  const Experiment& experiment_;
  std::mutex mutex_;
  std::set<int> written_;
};

void printStudyLine(const std::string& name, std::size_t runs, const Shard& shard, std::size_t gridRuns, int jobs,
                    bool parallelTiming) {
  std::printf("study '%s': %zu run%s", name.c_str(), runs, runs == 1 ? "" : "s");
  if (!shard.whole()) std::printf(" (shard %s of a grid of %zu)", shard.text().c_str(), gridRuns);
  std::printf(", %d job%s, cost timed %s\n", jobs, jobs == 1 ? "" : "s",
              parallelTiming && jobs > 1 ? "in parallel (--parallel-timing)" : "one run at a time");
  std::fflush(stdout);
}

/// Writes the gnuplot script `script` (if not empty) into .scratch as `stem.gp` and lists it.
void addPlotScript(OutputFolder& folder, const std::string& stem, const std::string& script, RunResult* run,
                   std::vector<std::string>& scripts, std::vector<RunResult*>& plotted) {
  if (script.empty()) return;
  folder.write(".scratch/" + stem + ".gp", script);
  scripts.push_back((folder.staging() / ".scratch" / (stem + ".gp")).string());
  plotted.push_back(run);
}

/// The plots of the first repetition of every run with a history: the run's own (its plotFile
/// set where it was drawn), and beside it its outputs and its track where it has them. Returns
/// the report's note on the plots that failed, "" if none did.
std::string drawRunPlots(const Experiment& experiment, OutputFolder& folder, StudyResult& study,
                         const HistoryFiles& histories, const std::string& gnuplot, int jobs) {
  std::vector<std::string> scripts;
  std::vector<RunResult*> plotted;  // nullptr: a plot drawn beside its run's, linked with it
  std::vector<std::string> referenced;
  for (const auto& [output, column] : experiment.log.outputTruth) referenced.push_back(output);
  for (auto& run : study.runs) {
    if (!histories.has(run.spec.index) || run.spec.repetition != 0) continue;
    const std::string stem = runFileStem(experiment, run.spec);
    const std::string history = histories.path(run.spec);
    addPlotScript(folder, stem, runPlotScript(history, "plots/" + stem + ".png", run), &run, scripts, plotted);
    addPlotScript(folder, stem + "-outputs",
                  outputPlotScript(history, "plots/" + stem + "-outputs.png", run, referenced), nullptr, scripts,
                  plotted);
    addPlotScript(folder, stem + "-track", trackPlotScript(history, "plots/" + stem + "-track.png", run), nullptr,
                  scripts, plotted);
  }
  std::error_code ec;
  fs::create_directories(folder.staging() / "plots", ec);
  const auto errors = renderPlots(gnuplot, scripts, folder.staging().string(), jobs);
  std::size_t failures = 0;
  std::string first;
  for (std::size_t i = 0; i < errors.size(); ++i) {
    if (!errors[i].empty()) {
      if (failures++ == 0) first = errors[i];
    } else if (plotted[i] != nullptr) {
      plotted[i]->plotFile = "plots/" + runFileStem(experiment, plotted[i]->spec) + ".png";
    }
  }
  return failures == 0 ? "" : std::to_string(failures) + " per-run plot(s) failed: " + first;
}

struct RunCounts {
  std::size_t done = 0, failed = 0, diverged = 0;
};

RunCounts countRuns(const StudyResult& study) {
  RunCounts c;
  for (const auto& run : study.runs) {
    c.done += run.done;
    c.failed += run.done && run.status == RunStatus::failed;
    c.diverged += run.done && run.status == RunStatus::diverged;
  }
  return c;
}

/// What the study's files say about how it ran, besides the runs themselves.
struct StudyFacts {
  const Experiment& experiment;
  const ValidationSummary& objects;
  const RunOptions& options;
  Shard shard;
  std::size_t gridRuns = 0;
  bool complete = false;
  std::string startedUtc;
};

void writeResults(OutputFolder& folder, const StudyFacts& f, const StudyResult& study, ReportContext context,
                  std::size_t runsHere, const std::string& gnuplot, int jobs) {
  ResultsHeader header;
  header.experiment = f.experiment.name;
  header.complete = f.complete;
  header.shard = f.shard;
  header.gridRuns = f.gridRuns;
  context.complete = f.complete;
  context.shard = f.shard;
  context.gridRuns = f.gridRuns;
  context.timing = study.timingMode;
  context.jobs = study.jobs;
  context.cpu = cpuModel();
  context.referenceTuning = f.options.referenceTuning;
  ManifestInput manifest;
  manifest.experiment = &f.experiment;
  manifest.objects = &f.objects;
  manifest.command = commandLine();
  manifest.referenceTuning = f.options.referenceTuning;
  manifest.shard = f.shard;
  manifest.gridRuns = f.gridRuns;
  manifest.runsHere = runsHere;
  manifest.complete = f.complete;
  manifest.jobs = study.jobs;
  manifest.timing = study.timingMode;
  manifest.wallSeconds = study.wallSeconds;
  manifest.startedUtc = f.startedUtc;
  writeStudyFiles(folder, f.experiment, study.runs, header, context, buildManifest(manifest), gnuplot, jobs);
}

/// The closing lines on stdout (and stderr, after a signal); returns the exit code.
int printSummary(const std::string& name, const std::string& where, const StudyResult& study, std::size_t runs,
                 bool complete, bool plots, bool stoppedRuns, bool signalled, int signal) {
  const RunCounts c = countRuns(study);
  std::printf("%s: %zu of %zu runs in %.1f s: %zu ok, %zu diverged, %zu failed%s\n", name.c_str(), c.done, runs,
              study.wallSeconds, c.done - c.failed - c.diverged, c.diverged, c.failed, complete ? "" : " (INCOMPLETE)");
  std::printf("  report    %s/report.md\n  results   %s/results.json, %s/results.csv\n  manifest  %s/manifest.json\n",
              where.c_str(), where.c_str(), where.c_str(), where.c_str());
  if (plots) std::printf("  plots     %s/plots/\n", where.c_str());
  if (stoppedRuns) {
    std::fprintf(stderr, "mbobs: interrupted: wrote the %zu runs that finished to %s, marked incomplete\n", c.done,
                 where.c_str());
    return kExitSignalBase + signal;
  }
  if (signalled) {
    std::fprintf(stderr, "mbobs: interrupted after the runs: the results in %s are complete%s\n", where.c_str(),
                 plots ? " (some plots may be missing)" : "");
    return kExitSignalBase + signal;
  }
  return c.failed > 0 ? kExitRunFailed : kExitOk;
}

int runExperiment(const RunOptions& o) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (o.jobs < 0) throw InputError("--jobs: expected a positive number of threads (0 or none: all cores)");
  const int jobs = o.jobs == 0 ? cores : o.jobs;
  const Shard shard = o.shard.empty() ? Shard{} : Shard::parse(o.shard, "--shard");

  // Everything is checked before anything runs.
  const Experiment experiment = readExperimentFile(o.file);
  const ValidationSummary objects = validateObjects(experiment, o.referenceTuning);
  const auto grid = expandGrid(experiment);
  const auto specs = selectShard(grid, shard);
  const std::string target = o.out.empty() ? defaultFolder(experiment.name) : o.out;
  // Signals are watched from here on (before any thread starts): the first stops the study
  // between runs, the second removes the staging folder and exits (signal_watch.hpp).
  std::atomic<bool> interrupted{false};
  SignalWatch signals(&interrupted);
  OutputFolder folder(target, o.force);
  const StagingGuard staged(folder.staging());
  const std::string started = utcNow();
  const std::string gnuplot = experiment.output.plots ? findGnuplot() : "";
  const bool runPlots = !gnuplot.empty();
  HistoryFiles histories(experiment);
  const std::string name = escapeControlBytes(experiment.name);  // printed: no terminal escapes from the file
  printStudyLine(name, specs.size(), shard, grid.size(), jobs, o.parallelTiming);

  Progress progress(stdout, ::isatty(STDOUT_FILENO) != 0);
  StudyOptions options;
  options.jobs = jobs;
  options.parallelTiming = o.parallelTiming;
  options.referenceTuning = o.referenceTuning;
  options.cancel = &interrupted;
  options.wantsHistory = [&](const RunSpec& spec) {
    return experiment.output.historyCsv || (runPlots && spec.repetition == 0);
  };
  const double historyClock = experiment.log.enabled ? experiment.log.timeOrigin : 0.0;
  options.onHistory = [&](const RunResult& run, const GroundTruth& truth, const EstimationResult& estimate,
                          const OutputHistory& outputs) {
    folder.write(histories.path(run.spec), historyCsv(run, truth, estimate, outputs, historyClock));
    histories.written(run.spec.index);
  };
  options.progress = [&](const std::string& pass, std::size_t done, std::size_t total, const RunResult& run) {
    progress.update(pass, done, total, run);
  };
  // During the runs a first signal stops the study; later (plots, files) it only makes the exit
  // code 128 + the signal; a second one stops at once.
  StudyResult study = runStudy(experiment, specs, options);
  progress.finish();
  const bool stopped = interrupted.load();

  ReportContext context;
  if (experiment.output.historyCsv)
    for (auto& run : study.runs)
      if (histories.has(run.spec.index)) run.historyFile = histories.path(run.spec);
  if (runPlots && !stopped) {
    const std::string note = drawRunPlots(experiment, folder, study, histories, gnuplot, jobs);
    if (!note.empty()) context.plotNotes.push_back(note);
  } else if (runPlots) {
    context.plotNotes.push_back("No per-run plots: the study was interrupted.");
  }
  std::error_code ec;
  fs::remove_all(folder.staging() / ".scratch", ec);

  const bool complete = study.complete && !stopped;
  const StudyFacts facts{experiment, objects, o, shard, grid.size(), complete, started};
  writeResults(folder, facts, study, context, countRuns(study).done, gnuplot, jobs);
  folder.commit();
  return printSummary(name, folder.target().string(), study, specs.size(), complete, runPlots, stopped,
                      interrupted.load(), signals.signal());
}

}  // namespace

Command addRunCommand(CLI::App& parent) {
  auto o = std::make_shared<RunOptions>();
  auto* app = parent.add_subcommand(
      "run",
      "Run a comparison study described by an experiment file (docs/experiment-format.md): every "
      "filter on every sensor set, model error and Monte Carlo repetition. Writes results.json, "
      "results.csv, report.md, plots/ and manifest.json into the output folder, which appears "
      "complete or not at all.");
  app->add_option("FILE", o->file, "Experiment file (JSON)")->required()->type_name("FILE.json");
  app->add_option("--out", o->out,
                  "Output folder (default results/<experiment name>); never replaced if it exists, "
                  "unless --force")
      ->type_name("DIR");
  app->add_flag("--force", o->force,
                "Replace an existing output folder (only one that is empty or holds a manifest.json)");
  app->add_option("--jobs,-j", o->jobs, "Runs at the same time (default: all cores); results do not depend on it")
      ->type_name("N");
  app->add_option("--shard", o->shard,
                  "Run only the K-th of N deterministic, disjoint slices of the grid (1 <= K <= N); "
                  "combine the shard folders with `mbobs merge`")
      ->type_name("K/N");
  app->add_flag("--parallel-timing", o->parallelTiming,
                "Time the runs while others run (faster, but costs are inflated); by default each "
                "run is timed on its own after the accuracy pass");
  app->add_flag("--reference-tuning", o->referenceTuning,
                "Ignore the filters' tuning overrides (run the reference's own tuning everywhere)");
  app->footer(
      "Exit codes: 0 every run finished (ok or diverged: see the report), 1 a run failed, "
      "2 bad input (nothing ran, or the results could not be written), 128 + N stopped by signal N "
      "(130 Ctrl-C, 143 SIGTERM, 129 SIGHUP: what finished is written, marked incomplete; a second "
      "signal stops at once and leaves nothing).");
  return {app, [o] { return runExperiment(*o); }};
}

}  // namespace mbobs::cli

#include "mbobs/runner/report.hpp"
#include "report_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

namespace mbobs::runner {
namespace {

enum class Metric { position, velocity, acceleration, cost, nees, nis };

/// The runs of one (model error, sensor set, filter) cell, summarised over repetitions.
struct Cell {
  std::vector<const RunResult*> runs;
  int ok = 0, diverged = 0, failed = 0;
  double mean[6] = {0, 0, 0, 0, 0, 0};
  double sd[6] = {0, 0, 0, 0, 0, 0};
  int count[6] = {0, 0, 0, 0, 0, 0};
  long long firstDivergence = -1;
  std::string firstMessage;
  FilterHealth health;
  int neesDimension = 0;
  double nisChannels = 0.0;
  bool tuned = false;

  bool has(Metric m) const { return count[static_cast<int>(m)] > 0; }
  double value(Metric m) const { return mean[static_cast<int>(m)]; }
};

using Key = std::tuple<int, int, int>;  // model error, sensor set, filter
constexpr double kPi = 3.14159265358979323846;

using report_text::fmt;
using report_text::md;

std::string ratio(double a, double b) {
  char buffer[32];
  const double r = a / b;
  if (std::isfinite(r) && r >= 100) std::snprintf(buffer, sizeof buffer, "%.0f", r);
  else std::snprintf(buffer, sizeof buffer, "%.2g", r);
  return buffer;
}

std::map<Key, Cell> summarise(const std::vector<RunResult>& runs) {
  std::map<Key, Cell> cells;
  std::map<Key, std::vector<double>> samples[6];
  for (const auto& r : runs) {
    if (!r.done) continue;
    const Key key{r.spec.modelError, r.spec.sensorSet, r.spec.filter};
    Cell& c = cells[key];
    c.runs.push_back(&r);
    c.tuned = c.tuned || r.tuned;
    if (r.status == RunStatus::ok) ++c.ok;
    if (r.status == RunStatus::diverged) {
      ++c.diverged;
      if (c.firstDivergence < 0 || r.divergedAtStep < c.firstDivergence) c.firstDivergence = r.divergedAtStep;
    }
    if (r.status == RunStatus::failed) ++c.failed;
    if (r.status != RunStatus::ok && c.firstMessage.empty()) c.firstMessage = r.message;
    c.health.updates += r.health.updates;
    c.health.skippedNonFinite += r.health.skippedNonFinite;
    c.health.notPositiveDefinite += r.health.notPositiveDefinite;
    c.health.nonConvergedIterations += r.health.nonConvergedIterations;
    c.health.gated += r.health.gated;
    if (r.status != RunStatus::ok) continue;
    if (r.usPerStep) samples[3][key].push_back(*r.usPerStep);
    if (!r.rmse) continue;  // a replayed log without truth: cost only
    samples[0][key].push_back(r.rmse->position);
    samples[1][key].push_back(r.rmse->velocity);
    samples[2][key].push_back(r.rmse->acceleration);
    if (r.neesMean) samples[4][key].push_back(*r.neesMean);
    c.neesDimension = r.neesDimension;
    if (r.nisMean) {
      samples[5][key].push_back(*r.nisMean);
      c.nisChannels = r.nisChannels;
    }
  }
  for (int m = 0; m < 6; ++m)
    for (const auto& [key, values] : samples[m]) {
      Cell& c = cells[key];
      double sum = 0.0;
      for (const double v : values) sum += v;
      const double mean = sum / static_cast<double>(values.size());
      double squares = 0.0;
      for (const double v : values) squares += (v - mean) * (v - mean);
      c.mean[m] = mean;
      c.sd[m] = values.size() > 1 ? std::sqrt(squares / static_cast<double>(values.size() - 1)) : 0.0;
      c.count[m] = static_cast<int>(values.size());
    }
  return cells;
}

/// Uncorrected-model RMSE per model error (the same for every sensor set and filter).
std::map<int, DofFigures> uncorrected(const std::vector<RunResult>& runs) {
  std::map<int, DofFigures> out;
  for (const auto& r : runs)
    if (r.done && r.uncorrectedRmse && !out.count(r.spec.modelError)) out[r.spec.modelError] = *r.uncorrectedRmse;
  return out;
}

class Writer {
public:
  Writer(const Experiment& e, const std::vector<RunResult>& runs, const ReportContext& context)
      : e_(e), runs_(runs), context_(context), cells_(summarise(runs)), uncorrected_(uncorrected(runs)) {
    for (const auto& r : runs)
      if (r.done) ++done_;
    for (const auto& r : runs)
      if (r.done && !r.dofNames.empty()) {
        dofs_ = r.dofNames;
        break;
      }
  }

  std::string text() {
    header();
    for (std::size_t m = 0; m < e_.modelErrors.size(); ++m) {
      if (e_.modelErrors.size() > 1) out_ << "\n## Model error: " << md(e_.modelErrors[m].name) << "\n";
      tables(static_cast<int>(m));
      horizontal(static_cast<int>(m));
      outputTables(static_cast<int>(m));
      referenceTables(static_cast<int>(m));
      reading(static_cast<int>(m));
    }
    consistency();
    health();
    unfinished();
    tuning();
    cost();
    plots();
    return out_.str();
  }

private:
  const Cell* cell(int m, int s, int f) const {
    const auto it = cells_.find(Key{m, s, f});
    return it == cells_.end() ? nullptr : &it->second;
  }

  std::string level() const { return e_.modelErrors.size() > 1 ? "###" : "##"; }
  /// False for a replayed log without truth columns: no RMSE of any kind exists.
  bool scored() const { return !e_.log.enabled || e_.log.truth; }

  void header() {
    out_ << "# " << md(e_.name) << "\n\n";
    if (!e_.note.empty()) out_ << e_.note << "\n\n";
    if (!context_.complete)
      out_ << "> **Incomplete study**: it was interrupted; " << done_ << " of " << runs_.size()
           << " runs finished (runs that did not are left out of every table; runs not timed have no cost).\n\n";
    if (!context_.shard.whole())
      out_ << "> **Shard " << context_.shard.text() << "**: this folder holds " << runs_.size() << " of the "
           << context_.gridRuns << " runs of the study; `mbobs merge` combines the shards into the full report.\n\n";
    if (context_.mergedShards > 0)
      out_ << "Merged from " << context_.mergedShards << " shards (`mbobs merge`).\n\n";
    int ok = 0, diverged = 0, failed = 0;
    for (const auto& r : runs_) {
      if (!r.done) continue;
      ok += r.status == RunStatus::ok;
      diverged += r.status == RunStatus::diverged;
      failed += r.status == RunStatus::failed;
    }
    std::string errors;
    for (const auto& m : e_.modelErrors) errors += (errors.empty() ? "" : "; ") + m.name;
    out_ << "- Model: `" << md(e_.modelPlugin) << "`"
         << (e_.modelParameters.empty() ? " (default parameters)" : " with " + md(e_.modelParameters.dump()))
         << "; the filters run on a copy with the model error" << (e_.modelErrors.size() > 1 ? "s " : " ")
         << md(errors) << ".\n";
    out_ << "- Δt = " << fmt(e_.dt) << " s, " << fmt(e_.duration) << " s simulated (" << e_.steps()
         << " filter steps per run); " << e_.repetitions << " Monte Carlo repetition"
         << (e_.repetitions == 1 ? "" : "s") << " (seed " << e_.seed << ", same noise for every filter).\n";
    if (e_.log.enabled)
      out_ << "- Readings replayed from the log `" << md(e_.log.file) << "`"
           << (e_.log.truth ? ", scored against its truth columns (the uncorrected model simulated as usual)"
               : e_.log.outputTruth.empty() ? " without truth: no RMSE or NEES, only the cost and the estimates"
                                            : " without the truth of the coordinates: scored by the model outputs "
                                              "the log measures (\"Against the log's measured references\")")
           << ".\n";
    out_ << "- " << done_ << " runs: " << ok << " ok, " << diverged << " diverged, " << failed << " failed.\n";
    if (context_.referenceTuning) out_ << "- Run with `--reference-tuning`: every tuning override was ignored.\n";
    out_ << "\nSensor sets:\n\n| sensor set | sensors | note |\n|---|---|---|\n";
    for (const auto& set : e_.sensorSets) {
      std::string sensors;
      for (const auto& sensor : set.sensors) {
        std::string item = sensor.plugin + " on " + sensor.parameters.value("attach", std::string("?"));
        nlohmann::json rest = sensor.parameters;
        rest.erase("attach");
        if (!rest.empty()) {
          item += ' ';
          item += rest.dump();
        }
        if (sensor.stdScale.size() == 1 && sensor.stdScale[0] != 1.0) item += " κ=" + fmt(sensor.stdScale[0]);
        else if (sensor.stdScale.size() > 1) item += " κ=" + nlohmann::json(sensor.stdScale).dump();
        sensors += (sensors.empty() ? "" : "; ") + item;
      }
      out_ << "| " << md(set.name) << " | " << md(sensors) << " | " << md(set.note) << " |\n";
    }
    out_ << "\nFilters (parameters not given take the filter's defaults for the model):\n\n"
         << "| filter | plugin | parameters | note |\n|---|---|---|---|\n";
    for (const auto& f : e_.filters) {
      std::string parameters = f.parameters.empty() ? "defaults" : f.parameters.dump();
      if (!f.overrides.empty()) parameters += " (overrides: see Tuning)";
      if (!f.sensorSets.empty()) {
        std::string only;
        for (const auto& s : f.sensorSets) only += (only.empty() ? "" : ", ") + s;
        parameters += "; only on " + only;
      }
      out_ << "| " << md(f.name) << " | " << md(f.plugin) << " | " << md(parameters) << " | " << md(f.note) << " |\n";
    }
  }

  std::string cellText(const Cell* c, Metric metric, bool best) const {
    if (c == nullptr) return "—";
    std::string numbers;
    const int mi = static_cast<int>(metric);
    if (c->has(metric)) {
      numbers = fmt(c->mean[mi]);
      if (c->count[mi] > 1) numbers += " ± " + fmt(c->sd[mi]);
      if (best) numbers = "**" + numbers + "**";
      if (c->tuned) numbers += "\\*";
    }
    std::string trouble;
    if (c->diverged > 0) {
      trouble = c->diverged == static_cast<int>(c->runs.size())
                    ? "diverged (step " + std::to_string(c->firstDivergence) + ")"
                    : std::to_string(c->diverged) + "/" + std::to_string(c->runs.size()) + " diverged";
    }
    if (c->failed > 0)
      trouble += (trouble.empty() ? "" : ", ") +
                 (c->failed == static_cast<int>(c->runs.size()) ? std::string("failed")
                                                                : std::to_string(c->failed) + " failed");
    if (numbers.empty() && trouble.empty()) return metric == Metric::cost ? "not timed" : "—";
    if (numbers.empty()) return trouble;
    return trouble.empty() ? numbers : numbers + " (" + trouble + ")";
  }

  void table(int m, Metric metric, const std::string& title, bool withUncorrected) {
    out_ << "\n" << level() << " " << title << "\n\n| filter |";
    for (const auto& set : e_.sensorSets) out_ << ' ' << md(set.name) << " |";
    out_ << "\n|---|";
    for (std::size_t s = 0; s < e_.sensorSets.size(); ++s) out_ << "---|";
    out_ << "\n";
    std::vector<int> best(e_.sensorSets.size(), -1);
    for (std::size_t s = 0; s < e_.sensorSets.size(); ++s)
      for (std::size_t f = 0; f < e_.filters.size(); ++f) {
        const Cell* c = cell(m, static_cast<int>(s), static_cast<int>(f));
        if (c == nullptr || !c->has(metric)) continue;
        const Cell* b = best[s] < 0 ? nullptr : cell(m, static_cast<int>(s), best[s]);
        if (b == nullptr || c->value(metric) < b->value(metric)) best[s] = static_cast<int>(f);
      }
    for (std::size_t f = 0; f < e_.filters.size(); ++f) {
      out_ << "| " << md(e_.filters[f].name) << " |";
      for (std::size_t s = 0; s < e_.sensorSets.size(); ++s)
        out_ << ' ' << cellText(cell(m, static_cast<int>(s), static_cast<int>(f)), metric, best[s] == static_cast<int>(f))
             << " |";
      out_ << "\n";
    }
    if (withUncorrected) {
      out_ << "| *uncorrected model* |";
      const auto it = uncorrected_.find(m);
      for (std::size_t s = 0; s < e_.sensorSets.size(); ++s) {
        if (it == uncorrected_.end()) {
          out_ << " — |";
          continue;
        }
        const double v = metric == Metric::position   ? it->second.position
                         : metric == Metric::velocity ? it->second.velocity
                                                      : it->second.acceleration;
        out_ << " *" << fmt(v) << "* |";
      }
      out_ << "\n";
    }
  }

  bool anyTuned(int m) const {
    for (const auto& [key, c] : cells_)
      if (std::get<0>(key) == m && c.tuned) return true;
    return false;
  }

  void tables(int m) {
    const std::string over = e_.repetitions > 1 ? ", mean ± standard deviation over the repetitions" : "";
    // A replayed log without truth has nothing to score against: tables of dashes would read as
    // "the filter does not run on that set".
    if (scored()) {
      table(m, Metric::position, "Position RMSE of the DOFs (mean over DOFs" + over + ")", true);
      table(m, Metric::velocity, "Velocity RMSE of the DOFs (mean over DOFs" + over + ")", true);
      table(m, Metric::acceleration, "Acceleration RMSE of the DOFs (mean over DOFs" + over + ")", true);
    } else {
      out_ << "\n" << level() << " Accuracy\n\nNo RMSE tables: the replayed log has no truth columns "
              "(`\"log\": {\"truth\": false}`), so there is nothing to score the coordinates against"
           << (e_.log.outputTruth.empty() ? "" : "; the model outputs it measures are scored below")
           << ". The estimates are in the plots (and in runs/ with `history_csv`); the filters' own "
              "consistency is the NIS below.\n";
    }
    table(m, Metric::cost, "Cost: µs per filter step (median of " + std::to_string(e_.timingRepetitions) +
                               " timed repetitions" + over + ")", false);
    out_ << "\nUnits are those of the DOF coordinates (rad, rad/s, rad/s² for the linkages' angles). "
            "The best value of each column is in bold; — means the filter does not run on that set.";
    if (anyTuned(m)) out_ << " \\* marks a tuning override (see Tuning).";
    if (dofs_.size() > 1) {
      std::string list;
      for (const auto& d : dofs_) list += (list.empty() ? "" : ", ") + d;
      out_ << " Per-DOF values (" << list << ") are in results.json and results.csv.";
    }
    out_ << "\n";
  }

  /// Mean over the ok runs of (m, s, f) of value(run) (NaN values left out); NaN if none.
  template <class F>
  double meanOver(int m, int s, int f, F&& value) const {
    const Cell* c = cell(m, s, f);
    if (c == nullptr) return std::nan("");
    double sum = 0.0;
    int count = 0;
    for (const auto* r : c->runs) {
      if (r->status != RunStatus::ok) continue;
      const double v = value(*r);
      if (!std::isfinite(v)) continue;
      sum += v;
      ++count;
    }
    return count > 0 ? sum / count : std::nan("");
  }

  /// The first finished run of (m, s) with value(run) finite (the uncorrected model's figures are
  /// the same for every filter of a model error).
  template <class F>
  double uncorrectedOf(int m, int s, F&& value) const {
    for (const auto& r : runs_)
      if (r.done && r.spec.modelError == m && r.spec.sensorSet == s && r.status != RunStatus::failed) {
        const double v = value(r);
        if (std::isfinite(v)) return v;
      }
    return std::nan("");
  }

  /// A replayed log's measured references ("output_truth"): per sensor set, every filter with
  /// the model it runs on, the RMSE of each referenced output over the steps that have a value
  /// (angles also in degrees), its cost and real-time factor.
  void referenceTables(int m) {
    if (!e_.log.enabled || e_.log.outputTruth.empty()) return;
    for (std::size_t s = 0; s < e_.sensorSets.size(); ++s) {
      out_ << "\n" << level() << " Against the log's measured references on " << md(e_.sensorSets[s].name)
           << ": RMSE over the instants the log has a value (" << md(e_.log.file.substr(e_.log.file.rfind('/') + 1))
           << ")\n\n| filter | model | status |";
      for (const auto& [output, column] : e_.log.outputTruth) {
        out_ << ' ' << md(output) << " |";
        if (isAngle(output)) out_ << ' ' << md(output.substr(0, output.size() - 4)) << " (deg) |";
      }
      out_ << " µs per step | real-time factor |\n|---|---|---|";
      for (const auto& [output, column] : e_.log.outputTruth) out_ << (isAngle(output) ? "---|---|" : "---|");
      out_ << "---|---|\n";
      std::vector<std::string> models;  // one uncorrected row per model, after the filters
      for (std::size_t f = 0; f < e_.filters.size(); ++f) {
        const Cell* c = cell(m, static_cast<int>(s), static_cast<int>(f));
        if (c == nullptr || c->runs.empty()) continue;
        const std::string& model = e_.filters[f].modelPlugin.empty() ? e_.modelPlugin : e_.filters[f].modelPlugin;
        if (std::find(models.begin(), models.end(), model) == models.end()) models.push_back(model);
        const RunResult& first = *c->runs.front();
        const std::string status = first.status == RunStatus::diverged
                                       ? "diverged at step " + std::to_string(first.divergedAtStep) +
                                             " (figures until then)"
                                       : toString(first.status);
        out_ << "| " << md(e_.filters[f].name) << " | " << md(model) << " | " << status << " |";
        referenceCells(first.outputNames, first.outputsRmse);
        out_ << ' ' << (first.usPerStep ? fmt(*first.usPerStep) : "—") << " | "
             << (first.realTimeFactor ? fmt(*first.realTimeFactor) : "—") << " |\n";
      }
      for (const auto& model : models)
        for (const auto& r : runs_)
          if (r.done && r.spec.modelError == m && r.spec.sensorSet == static_cast<int>(s) && r.model == model) {
            out_ << "| *uncorrected model* | " << md(model) << " | open loop |";
            referenceCells(r.outputNames, r.outputsUncorrectedRmse);
            out_ << " | |\n";
            break;
          }
    }
    out_ << "\nA diverged run's figures cover the steps before it diverged (see Health); the uncorrected "
            "model is the filter's model driven by the same inputs with no correction; n/a: the model has no "
            "such output, or no value there.\n";
  }

  /// The cells of referenceTables for one row: each referenced output's figure (and degrees).
  void referenceCells(const std::vector<std::string>& names, const std::vector<double>& values) {
    for (const auto& [output, column] : e_.log.outputTruth) {
      const auto it = std::find(names.begin(), names.end(), output);
      const auto j = static_cast<std::size_t>(it - names.begin());
      const double v = it == names.end() || j >= values.size() ? std::nan("") : values[j];
      out_ << ' ' << fmt(v) << " |";
      if (isAngle(output)) out_ << ' ' << fmt(v * 180.0 / kPi) << " |";
    }
  }

  static bool isAngle(const std::string& output) {
    return output.size() > 4 && output.compare(output.size() - 4, 4, "_rad") == 0;
  }

  /// sqrt(rmse_x² + rmse_y²) when the DOFs include coordinates named "x" and "y" (a vehicle's
  /// position on the ground), from the per-DOF RMSE of each run.
  void horizontal(int m) {
    if (!scored()) return;
    const auto ix = std::find(dofs_.begin(), dofs_.end(), "x");
    const auto iy = std::find(dofs_.begin(), dofs_.end(), "y");
    if (ix == dofs_.end() || iy == dofs_.end()) return;
    const auto jx = static_cast<std::size_t>(ix - dofs_.begin());
    const auto jy = static_cast<std::size_t>(iy - dofs_.begin());
    const auto of = [&](const std::optional<DofFigures>& f) {
      if (!f || f->positionPerDof.size() <= std::max(jx, jy)) return std::nan("");
      return std::hypot(f->positionPerDof[jx], f->positionPerDof[jy]);
    };
    out_ << "\n" << level() << " Horizontal position RMSE, sqrt(rmse_x² + rmse_y²), m"
         << (e_.repetitions > 1 ? " (mean over the repetitions)" : "") << "\n\n| filter |";
    for (const auto& set : e_.sensorSets) out_ << ' ' << md(set.name) << " |";
    out_ << "\n|---|";
    for (std::size_t s = 0; s < e_.sensorSets.size(); ++s) out_ << "---|";
    out_ << "\n";
    for (std::size_t f = 0; f < e_.filters.size(); ++f) {
      out_ << "| " << md(e_.filters[f].name) << " |";
      for (std::size_t s = 0; s < e_.sensorSets.size(); ++s) {
        const Cell* c = cell(m, static_cast<int>(s), static_cast<int>(f));
        out_ << ' ' << (c == nullptr ? std::string("—")
                                     : fmt(meanOver(m, static_cast<int>(s), static_cast<int>(f),
                                                    [&](const RunResult& r) { return of(r.rmse); })))
             << " |";
      }
      out_ << "\n";
    }
    out_ << "| *uncorrected model* |";
    for (std::size_t s = 0; s < e_.sensorSets.size(); ++s)
      out_ << " *" << fmt(uncorrectedOf(m, static_cast<int>(s), [&](const RunResult& r) { return of(r.uncorrectedRmse); }))
           << "* |";
    out_ << "\n";
  }

  /// Per sensor set: the RMSE of every model output, a row per filter and the uncorrected model.
  void outputTables(int m) {
    if (!scored()) return;
    std::vector<std::string> names;
    for (const auto& r : runs_)
      if (r.done && r.spec.modelError == m && !r.outputNames.empty()) {
        names = r.outputNames;
        break;
      }
    if (names.empty()) return;
    const auto indexOf = [](const RunResult& r, const std::string& name) {
      const auto it = std::find(r.outputNames.begin(), r.outputNames.end(), name);
      return it == r.outputNames.end() ? std::size_t(-1) : static_cast<std::size_t>(it - r.outputNames.begin());
    };
    for (std::size_t s = 0; s < e_.sensorSets.size(); ++s) {
      out_ << "\n" << level() << " Model outputs on " << md(e_.sensorSets[s].name)
           << ": RMSE against the true model's outputs (units in the names"
           << (e_.repetitions > 1 ? ", mean over the repetitions" : "") << ")\n\n| filter |";
      for (const auto& name : names) out_ << ' ' << md(name) << " |";
      out_ << "\n|---|";
      for (std::size_t j = 0; j < names.size(); ++j) out_ << "---|";
      out_ << "\n";
      for (std::size_t f = 0; f < e_.filters.size(); ++f) {
        if (cell(m, static_cast<int>(s), static_cast<int>(f)) == nullptr) continue;
        out_ << "| " << md(e_.filters[f].name) << " |";
        for (const auto& name : names)
          out_ << ' ' << fmt(meanOver(m, static_cast<int>(s), static_cast<int>(f), [&](const RunResult& r) {
            const std::size_t j = indexOf(r, name);
            return j < r.outputsRmse.size() ? r.outputsRmse[j] : std::nan("");
          })) << " |";
        out_ << "\n";
      }
      out_ << "| *uncorrected model* |";
      for (const auto& name : names)
        out_ << " *" << fmt(uncorrectedOf(m, static_cast<int>(s), [&](const RunResult& r) {
          const std::size_t j = indexOf(r, name);
          return j < r.outputsUncorrectedRmse.size() ? r.outputsUncorrectedRmse[j] : std::nan("");
        })) << "* |";
      out_ << "\n";
    }
  }

  /// What the reading of one model error gathers over its sensor sets.
  struct ReadingTally {
    std::map<int, std::vector<std::string>> wins, cheapest;  // filter → the sets it is best on
    std::vector<std::string> notTracking, unfinished;
    int columns = 0;  // sensor sets with at least one ranked filter
  };

  void reading(int m) {
    out_ << "\n" << level() << " Reading\n\n";
    ReadingTally tally;
    for (std::size_t s = 0; s < e_.sensorSets.size(); ++s) readingOfSet(m, static_cast<int>(s), tally);
    if (tally.columns > 1) readingOverall(tally);
    readingRunsAndTracking(tally);
  }

  /// The line of sensor set s: the most accurate filters, the cheapest, the trade-offs.
  void readingOfSet(int m, int s, ReadingTally& tally) {
    const auto u = uncorrected_.find(m);
    const std::string& set = e_.sensorSets[static_cast<std::size_t>(s)].name;
    std::vector<int> ranked;
    for (std::size_t f = 0; f < e_.filters.size(); ++f) {
      const Cell* c = cell(m, s, static_cast<int>(f));
      if (c == nullptr) continue;
      if (c->diverged + c->failed > 0)
        tally.unfinished.push_back(e_.filters[f].name + " on " + set +
                                   (c->diverged > 0 ? " (diverged at step " + std::to_string(c->firstDivergence) + ")"
                                                    : " (failed)"));
      if (c->has(Metric::position)) ranked.push_back(static_cast<int>(f));
    }
    if (ranked.empty()) return;
    ++tally.columns;
    std::sort(ranked.begin(), ranked.end(), [&](int a, int b) {
      return cell(m, s, a)->value(Metric::position) < cell(m, s, b)->value(Metric::position);
    });
    const double bestRmse = cell(m, s, ranked[0])->value(Metric::position);
    tally.wins[ranked[0]].push_back(set);
    out_ << "- **" << md(set) << "**: most accurate **" << md(e_.filters[static_cast<std::size_t>(ranked[0])].name)
         << "** (position RMSE " << fmt(bestRmse);
    if (u != uncorrected_.end() && bestRmse > 0)
      out_ << ", " << ratio(u->second.position, bestRmse) << "× below the uncorrected model";
    out_ << ")";
    if (ranked.size() > 1) {
      const Cell* second = cell(m, s, ranked[1]);
      out_ << ", then " << md(e_.filters[static_cast<std::size_t>(ranked[1])].name) << " ("
           << fmt(second->value(Metric::position)) << ")";
    }
    readingCost(m, s, ranked, tally);
    out_ << ".\n";
    for (const int f : ranked) {
      const double v = cell(m, s, f)->value(Metric::position);
      const bool behind = v > 10.0 * bestRmse;
      const bool noBetter = u != uncorrected_.end() && v >= u->second.position;
      if (behind || noBetter)
        tally.notTracking.push_back(e_.filters[static_cast<std::size_t>(f)].name + " on " + set + " (position RMSE " +
                                    fmt(v) + (noBetter ? ", no better than the uncorrected model" : "") +
                                    (behind && !noBetter ? ", " + ratio(v, bestRmse) + "× the best" : "") + ")");
    }
  }

  /// The cheapest of the ranked filters on set s, and those no other beats in both accuracy and cost.
  void readingCost(int m, int s, const std::vector<int>& ranked, ReadingTally& tally) {
    std::vector<int> timed;
    for (const int f : ranked)
      if (cell(m, s, f)->has(Metric::cost)) timed.push_back(f);
    if (timed.empty()) return;
    const int cheap = *std::min_element(timed.begin(), timed.end(), [&](int a, int b) {
      return cell(m, s, a)->value(Metric::cost) < cell(m, s, b)->value(Metric::cost);
    });
    tally.cheapest[cheap].push_back(e_.sensorSets[static_cast<std::size_t>(s)].name);
    out_ << "; cheapest " << md(e_.filters[static_cast<std::size_t>(cheap)].name) << " ("
         << fmt(cell(m, s, cheap)->value(Metric::cost)) << " µs/step)";
    std::string list;
    for (const int f : timed) {
      const Cell* c = cell(m, s, f);
      bool dominated = false;
      for (const int g : timed) {
        const Cell* d = cell(m, s, g);
        if (g != f && d->value(Metric::position) <= c->value(Metric::position) &&
            d->value(Metric::cost) <= c->value(Metric::cost) &&
            (d->value(Metric::position) < c->value(Metric::position) || d->value(Metric::cost) < c->value(Metric::cost)))
          dominated = true;
      }
      if (!dominated) list += (list.empty() ? "" : ", ") + md(e_.filters[static_cast<std::size_t>(f)].name);
    }
    out_ << "; best trade-offs (no other filter both more accurate and cheaper): " << list;
  }

  /// Over the sensor sets: who is most accurate on how many, and the cheapest.
  void readingOverall(ReadingTally& tally) {
    std::vector<std::pair<int, int>> order;  // wins, filter
    for (const auto& [f, sets] : tally.wins) order.push_back({static_cast<int>(sets.size()), f});
    std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first > b.first : a.second < b.second;
    });
    out_ << "- Overall, most accurate: ";
    for (std::size_t i = 0; i < order.size(); ++i) {
      const auto& sets = tally.wins[order[i].second];
      std::string list;
      for (const auto& set : sets) list += (list.empty() ? "" : ", ") + md(set);
      out_ << (i == 0 ? "" : "; ") << "**" << md(e_.filters[static_cast<std::size_t>(order[i].second)].name) << "** on "
           << sets.size() << " of " << tally.columns << " sensor sets (" << list << ")";
    }
    out_ << ".";
    if (!tally.cheapest.empty()) {
      out_ << " Cheapest: ";
      bool first = true;
      for (const auto& [f, sets] : tally.cheapest) {
        out_ << (first ? "" : "; ") << md(e_.filters[static_cast<std::size_t>(f)].name) << " on " << sets.size()
             << " of " << tally.columns;
        first = false;
      }
      out_ << ".";
    }
    out_ << "\n";
  }

  /// The runs that did not finish, and the filters that do not track.
  void readingRunsAndTracking(const ReadingTally& tally) {
    if (tally.unfinished.empty()) {
      out_ << "- Every filter ran to the end on every sensor set.\n";
    } else {
      out_ << "- Did not run to the end: ";
      for (std::size_t i = 0; i < tally.unfinished.size(); ++i) out_ << (i == 0 ? "" : "; ") << md(tally.unfinished[i]);
      out_ << ".\n";
    }
    if (!scored()) {
      out_ << "- Whether the filters track cannot be judged here: the log has no truth to compare with.\n";
    } else if (tally.notTracking.empty()) {
      out_ << "- Every filter that ran to the end tracks the mechanism (position RMSE below the uncorrected "
              "model's and within 10× the best filter's on the set).\n";
    } else {
      out_ << "- Not tracking (position RMSE not below the uncorrected model's, or more than 10× the best "
              "filter's on the set): ";
      for (std::size_t i = 0; i < tally.notTracking.size(); ++i) out_ << (i == 0 ? "" : "; ") << md(tally.notTracking[i]);
      out_ << ".\n";
    }
  }

  void consistency() {
    out_ << "\n## Consistency\n\nMean NEES: the squared Mahalanobis distance of the true error of the "
            "quantities the filter estimates (its dimension in brackets: a consistent filter averages "
            "about its dimension), mean over steps"
         << (e_.repetitions > 1 ? " and repetitions" : "") << ".\n\n| filter |";
    for (const auto& set : e_.sensorSets) out_ << ' ' << md(set.name) << " |";
    out_ << "\n|---|";
    for (std::size_t s = 0; s < e_.sensorSets.size(); ++s) out_ << "---|";
    out_ << "\n";
    for (std::size_t m = 0; m < e_.modelErrors.size(); ++m)
      for (std::size_t f = 0; f < e_.filters.size(); ++f) {
        out_ << "| " << md(e_.filters[f].name)
             << (e_.modelErrors.size() > 1 ? " / " + md(e_.modelErrors[m].name) : std::string()) << " |";
        for (std::size_t s = 0; s < e_.sensorSets.size(); ++s) {
          const Cell* c = cell(static_cast<int>(m), static_cast<int>(s), static_cast<int>(f));
          if (c == nullptr || !c->has(Metric::nees)) out_ << " — |";
          else out_ << ' ' << fmt(c->value(Metric::nees)) << " (" << c->neesDimension << ") |";
        }
        out_ << "\n";
      }
    out_ << "\nMean NIS: the normalized innovation squared νᵀ S⁻¹ ν of the readings each step applied, "
            "with S the innovation covariance the filter itself used (a consistent filter averages about "
            "the number of channels, in brackets), mean over the steps with readings. — : the filter does "
            "not form S (CEKF integrates a continuous-time Riccati equation, DIEKFpm iterates with its "
            "constraints as extra measurements).\n\n| filter |";
    for (const auto& set : e_.sensorSets) out_ << ' ' << md(set.name) << " |";
    out_ << "\n|---|";
    for (std::size_t s = 0; s < e_.sensorSets.size(); ++s) out_ << "---|";
    out_ << "\n";
    for (std::size_t m = 0; m < e_.modelErrors.size(); ++m)
      for (std::size_t f = 0; f < e_.filters.size(); ++f) {
        out_ << "| " << md(e_.filters[f].name)
             << (e_.modelErrors.size() > 1 ? " / " + md(e_.modelErrors[m].name) : std::string()) << " |";
        for (std::size_t s = 0; s < e_.sensorSets.size(); ++s) {
          const Cell* c = cell(static_cast<int>(m), static_cast<int>(s), static_cast<int>(f));
          if (c == nullptr || !c->has(Metric::nis)) out_ << " — |";
          else out_ << ' ' << fmt(c->value(Metric::nis)) << " (" << fmt(c->nisChannels) << ") |";
        }
        out_ << "\n";
      }
  }

  void health() {
    out_ << "\n## Numerical health\n\nCounters summed over the repetitions of each run (results.json "
            "`health` has them per run): readings skipped for NaN/Inf, steps whose covariance failed a "
            "Cholesky test, inner iterations that hit their limit, readings rejected by a gate.\n\n";
    std::ostringstream rows;
    for (const auto& [key, c] : cells_) {
      const auto& h = c.health;
      if (h.skippedNonFinite + h.notPositiveDefinite + h.nonConvergedIterations + h.gated == 0) continue;
      rows << "| " << md(e_.filters[static_cast<std::size_t>(std::get<2>(key))].name) << " | "
           << md(e_.sensorSets[static_cast<std::size_t>(std::get<1>(key))].name)
           << (e_.modelErrors.size() > 1 ? " / " + md(e_.modelErrors[static_cast<std::size_t>(std::get<0>(key))].name)
                                         : std::string())
           << " | " << h.updates << " | " << h.skippedNonFinite << " | " << h.notPositiveDefinite << " | "
           << h.nonConvergedIterations << " | " << h.gated << " |\n";
    }
    if (rows.str().empty()) {
      out_ << "No filter reported numerical trouble: every counter is 0.\n";
      return;
    }
    out_ << "| filter | sensor set | updates | non-finite skipped | covariance not PD | iterations at limit | gated |\n"
            "|---|---|---|---|---|---|---|\n"
         << rows.str() << "\nEvery other run: all counters 0.\n";
  }

  void unfinished() {
    std::vector<const RunResult*> list;
    for (const auto& r : runs_)
      if (r.done && r.status != RunStatus::ok) list.push_back(&r);
    if (list.empty()) return;
    out_ << "\n## Runs that did not finish\n\n| run | filter | sensor set | repetition | status | step | "
            "position RMSE until then | message |\n|---|---|---|---|---|---|---|---|\n";
    std::size_t shown = 0;
    for (const auto* r : list) {
      if (++shown > 40) break;
      out_ << "| " << r->spec.index << " | " << md(r->filter) << " | " << md(r->sensorSet) << " | " << r->spec.repetition
           << " | " << toString(r->status) << " | "
           << (r->divergedAtStep >= 0 ? std::to_string(r->divergedAtStep) : std::string("—")) << " | "
           << (r->status == RunStatus::diverged && r->rmse ? fmt(r->rmse->position) : std::string("—")) << " | "
           << md(r->message) << " |\n";
    }
    if (list.size() > 40) out_ << "\n(" << list.size() - 40 << " more in results.json.)\n";
    out_ << "\nA diverged run has no RMSE: its figures over the steps before the divergence are results.json's "
            "`rmse_until_divergence` (the column above) and are in none of the tables.\n";
  }

  void tuning() {
    bool any = false;
    for (const auto& f : e_.filters) any = any || !f.overrides.empty();
    if (!any) return;
    out_ << "\n## Tuning\n\n";
    if (context_.referenceTuning)
      out_ << "This study was run with `--reference-tuning`: the overrides below were **not** applied.\n\n";
    else
      out_ << "These overrides replace the filter's parameters on the sensor sets named (the cells marked \\*); "
              "`mbobs run --reference-tuning` runs the same study without them.\n\n";
    out_ << "| filter | sensor sets | parameters | why |\n|---|---|---|---|\n";
    for (const auto& f : e_.filters)
      for (const auto& o : f.overrides) {
        std::string sets;
        for (const auto& s : o.sensorSets) sets += (sets.empty() ? "" : ", ") + s;
        std::string parameters = o.parameters.empty() && !o.stdScale.empty() ? "" : o.parameters.dump();
        if (!o.stdScale.empty()) parameters += (parameters.empty() ? "std_scale " : "; std_scale ") + o.stdScaleJson().dump();
        out_ << "| " << md(f.name) << " | " << md(sets) << " | " << md(parameters) << " | " << md(o.note) << " |\n";
      }
  }

  void cost() {
    out_ << "\n## How cost was measured\n\nOnly the filter steps are timed (not the ground truth, the "
            "synthetic readings or any I/O), with a monotonic clock; each run is timed "
         << e_.timingRepetitions << " time" << (e_.timingRepetitions == 1 ? "" : "s")
         << " and the median kept; real-time factor = simulated seconds / wall seconds (in results.json). ";
    if (context_.mergedShards > 0)
      out_ << (context_.timing == "parallel"
                   ? "Some shards timed their runs **in parallel** (`--parallel-timing`): those costs are inflated"
                   : "Each shard timed its runs **sequentially** (no two timed runs of a shard overlapped)")
           << "; shards that ran at the same time on one machine shared its CPU (the shards' hosts and "
              "options are in manifest.json, `merged_from`).";
    else if (context_.timing == "parallel")
      out_ << "**Timed in parallel** (`--parallel-timing`, " << context_.jobs
           << " threads): timed runs shared the CPU, so these costs are inflated and noisier.";
    else if (context_.jobs > 1)
      out_ << "Timed **sequentially**: the accuracy pass ran on " << context_.jobs
           << " threads, then every run was timed again on its own, one at a time, so no two timed runs "
              "overlapped.";
    else
      out_ << "Timed **sequentially** (one job): no two timed runs overlapped.";
    out_ << " CPU: " << md(context_.cpu) << ".\n";
  }

  void plots() {
    out_ << "\n## Plots\n\n";
    for (const auto& note : context_.plotNotes) out_ << "- " << md(note) << "\n";
    if (!context_.studyPlot.empty())
      out_ << "![accuracy against cost](" << context_.studyPlot << ")\n\n";
    std::map<std::pair<int, int>, std::string> links;  // (set, filter) → plot (repetition 0, first model error)
    for (const auto& r : runs_)
      if (r.done && !r.plotFile.empty() && r.spec.repetition == 0)
        links.insert({{r.spec.sensorSet, r.spec.filter}, r.plotFile});
    if (links.empty()) {
      if (context_.plotNotes.empty() && context_.studyPlot.empty()) out_ << "No plots were drawn.\n";
      return;
    }
    const bool hasTrack = std::find(dofs_.begin(), dofs_.end(), "x") != dofs_.end() &&
                           std::find(dofs_.begin(), dofs_.end(), "y") != dofs_.end();
    out_ << "Per run (repetition 0): truth, uncorrected model and estimate with its ±2σ band"
         << (hasTrack ? "; track: y against x on the ground" : "")
         << (e_.log.enabled && !e_.log.outputTruth.empty()
                 ? "; outputs against the log: each referenced output's estimate ±2σ and the log's value, "
                   "and the error with ±2σ"
                 : "")
         << ".\n\n| filter |";
    for (const auto& set : e_.sensorSets) out_ << ' ' << md(set.name) << " |";
    out_ << "\n|---|";
    for (std::size_t s = 0; s < e_.sensorSets.size(); ++s) out_ << "---|";
    out_ << "\n";
    for (std::size_t f = 0; f < e_.filters.size(); ++f) {
      out_ << "| " << md(e_.filters[f].name) << " |";
      for (std::size_t s = 0; s < e_.sensorSets.size(); ++s) {
        const auto it = links.find({static_cast<int>(s), static_cast<int>(f)});
        std::string cellText = it == links.end() ? std::string("—") : "[plot](" + it->second + ")";
        if (it != links.end() && hasTrack) {
          std::string track = it->second;
          track.replace(track.size() - 4, 4, "-track.png");
          cellText += ", [track](" + track + ")";
        }
        if (it != links.end() && e_.log.enabled && !e_.log.outputTruth.empty()) {
          std::string outputs = it->second;
          outputs.replace(outputs.size() - 4, 4, "-outputs.png");
          cellText += ", [outputs against the log](" + outputs + ")";
        }
        out_ << ' ' << cellText << " |";
      }
      out_ << "\n";
    }
  }

  const Experiment& e_;
  const std::vector<RunResult>& runs_;
  const ReportContext& context_;
  std::map<Key, Cell> cells_;
  std::map<int, DofFigures> uncorrected_;
  std::vector<std::string> dofs_;
  std::size_t done_ = 0;
  std::ostringstream out_;
};

}  // namespace

std::string reportMarkdown(const Experiment& experiment, const std::vector<RunResult>& runs,
                           const ReportContext& context) {
  return Writer(experiment, runs, context).text();
}

}  // namespace mbobs::runner

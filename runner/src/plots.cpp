#include "mbobs/runner/plots.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "mbobs/runner/history.hpp"
#include "mbobs/text.hpp"
#include "thread_start.hpp"

extern char** environ;

namespace mbobs::runner {
namespace {

namespace fs = std::filesystem;

/// The data modifiers of a history CSV: its header skipped, and at most about 20,000 points a
/// curve (a 550 s drive at 5 ms has 110,000 rows; gnuplot would spend minutes on them, and a
/// 1500-pixel plot shows no more).
std::string historyRows(const RunResult& run) {
  const long long every = std::max(1LL, (run.steps + 19999) / 20000);
  return every == 1 ? " skip 1" : " skip 1 every " + std::to_string(every);
}

}  // namespace

std::string gnuplotString(const std::string& text) {
  std::string out = "'";
  for (const char c : escapeControlBytes(text)) {
    if (c == '\'') out += "\u2019";  // gnuplot's own escape '' is misread next to another quote ('''' or '''x)
    else out += c;
  }
  return out + "'";
}

std::string findGnuplot() {
  const char* path = std::getenv("PATH");
  std::string folders = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= folders.size()) {
    const auto end = std::min(folders.find(':', start), folders.size());
    const std::string folder = folders.substr(start, end - start);
    if (!folder.empty()) {
      const std::string candidate = folder + "/gnuplot";
      if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    start = end + 1;
  }
  return "";
}

std::string dofUnit(const std::string& dof) {
  const bool angle = dof.rfind("theta", 0) == 0 || dof.rfind("phi", 0) == 0 || dof.rfind("psi", 0) == 0 ||
                     dof.find("angle") != std::string::npos || dof == "yaw" || dof == "pitch" || dof == "roll";
  return angle ? "rad" : "m";
}

namespace {

const char* kQuantities[] = {"position", "velocity", "acceleration"};

std::string timeUnit(const std::string& unit, int order) {
  return order == 0 ? unit : order == 1 ? unit + "/s" : unit + "/s²";
}

/// The title of a run's figure: filter, sensor set, model, model error, repetition, status.
std::string runTitle(const RunResult& run) {
  return run.filter + " on " + run.sensorSet + " (" + run.model + ", " + run.modelError + ", repetition " +
         std::to_string(run.spec.repetition) + ", " + toString(run.status) +
         (run.status == RunStatus::diverged ? " at step " + std::to_string(run.divergedAtStep) : "") + ")";
}

/// For a diverged run, T_DIVERGED: the history's first t plus the steps until it diverged.
std::string divergenceTime(const std::string& csv, const RunResult& run) {
  if (run.status != RunStatus::diverged) return "";
  std::ostringstream s;
  s << "stats " << gnuplotString(csv) << " skip 1 using 1 nooutput\n"
    << "T_DIVERGED = STATS_min + " << run.divergedAtStep << " * " << run.dt << "\n"
    << "EARLY = T_DIVERGED < (STATS_min + STATS_max) / 2\n";
  return s.str();
}

/// A dashed red line at T_DIVERGED on every panel, labelled on the side with room for it.
std::string divergenceMarker(const RunResult& run) {
  if (run.status != RunStatus::diverged) return "";
  const std::string label = gnuplotString("diverged (step " + std::to_string(run.divergedAtStep) + ")");
  std::ostringstream s;
  s << "set arrow 1 from T_DIVERGED, graph 0 to T_DIVERGED, graph 1 nohead lw 2 dt 2 lc rgb '#d62728' front\n"
    << "if (EARLY) { set label 1 " << label << " at T_DIVERGED, graph 0.92 left offset 0.7,0 textcolor rgb '#d62728' "
    << "front } else { set label 1 " << label << " at T_DIVERGED, graph 0.92 right offset -0.7,0 textcolor rgb "
    << "'#d62728' front }\n";
  return s.str();
}

/// The axis label of a model output: an angle in degrees (the field's unit), otherwise the name
/// with its unit suffix written as a unit ("yaw_rate_rad_s" → "yaw_rate (rad/s)").
std::string outputLabel(const std::string& name) {
  static const std::pair<const char*, const char*> suffixes[] = {
      {"_rad_s2", "rad/s²"}, {"_rad_s", "rad/s"}, {"_rad", "deg"}, {"_m_s2", "m/s²"}, {"_m_s", "m/s"},
      {"_m", "m"},           {"_Nm", "N·m"},      {"_N", "N"},     {"_deg", "deg"}};
  for (const auto& [suffix, unit] : suffixes) {
    const std::string tail = suffix;
    if (name.size() > tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0)
      return name.substr(0, name.size() - tail.size()) + " (" + unit + ")";
  }
  return name;
}

/// The preamble of a run's figure of `rows` panels per column, and, for a diverged run, the
/// time it diverged at (T_DIVERGED: the history's first t plus the steps until then).
std::string runPreamble(const std::string& csv, const std::string& png, const RunResult& run, int rows,
                        const std::string& what) {
  std::ostringstream s;
  s << "set terminal pngcairo size 1500," << std::max(1, rows) * 380 + 80 << " noenhanced font ',10'\n"
    << "set encoding utf8\n"
    << "set output " << gnuplotString(png) << "\n"
    << "set datafile separator ','\n";
  s << divergenceTime(csv, run) << "set multiplot layout " << std::max(1, rows) << ",3 title "
    << gnuplotString(runTitle(run) + what) << "\n"
    << "set grid\nset xlabel 't (s)'\nset bmargin 6\nset key bmargin horizontal center box opaque\n"
    << "set style fill transparent solid 0.25 noborder\n"
    << divergenceMarker(run);
  return s.str();
}

/// A run without truth (a replayed log): the estimate of each DOF with its ±2σ band.
std::string trajectoryPlotScript(const std::string& csv, const std::string& png, const RunResult& run) {
  const int f = static_cast<int>(run.dofNames.size());
  std::ostringstream s;
  s << runPreamble(csv, png, run, f, ": estimate with its ±2σ band (no truth to compare with)");
  for (int j = 0; j < f; ++j)
    for (int kind = 0; kind < 3; ++kind) {
      const int base = 2 + kHistoryColumnsPerDof * j + 4 * kind;  // truth column
      const std::string dof = run.dofNames[static_cast<std::size_t>(j)];
      const std::string unit = timeUnit(dofUnit(dof), kind);
      s << "set title " << gnuplotString(dof + " " + kQuantities[kind]) << "\nset ylabel "
        << gnuplotString(dof + " (" + unit + ")") << "\nplot ";
      if (kind < 2)
        s << gnuplotString(csv) << historyRows(run) << " using 1:($" << base + 1 << "-2*$" << base + 3 << "):($"
          << base + 1 << "+2*$" << base + 3 << ") with filledcurves lc rgb '#4a90d9' title 'estimate ±2σ', ";
      s << gnuplotString(csv) << historyRows(run) << " using 1:" << base + 1
        << " with lines lw 1.5 lc rgb '#1f4fbf' title 'estimate'\n";
    }
  s << "unset multiplot\n";
  return s.str();
}

}  // namespace

std::string runPlotScript(const std::string& csv, const std::string& png, const RunResult& run) {
  if (!run.scored) return trajectoryPlotScript(csv, png, run);
  const int f = static_cast<int>(run.dofNames.size());
  std::ostringstream s;
  s << runPreamble(csv, png, run, f, ": estimation error against time");
  for (int j = 0; j < f; ++j)
    for (int kind = 0; kind < 3; ++kind) {
      const int truth = 2 + kHistoryColumnsPerDof * j + 4 * kind;
      const std::string t = std::to_string(truth), e = std::to_string(truth + 1), sd = std::to_string(truth + 3);
      const std::string dof = run.dofNames[static_cast<std::size_t>(j)];
      const std::string unit = timeUnit(dofUnit(dof), kind);
      s << "set title " << gnuplotString(dof + " " + kQuantities[kind] + " error") << "\nset ylabel "
        << gnuplotString("estimate − truth (" + unit + ")") << "\nplot ";
      if (kind < 2)  // the filter's own ±2σ about zero: a consistent filter's error stays inside ~95 % of the time
        s << gnuplotString(csv) << historyRows(run) << " using 1:(-2*$" << sd << "):(2*$" << sd
          << ") with filledcurves lc rgb '#4a90d9' title '±2σ of the filter', ";
      s << gnuplotString(csv) << historyRows(run) << " using 1:($" << e << "-$" << t
        << ") with lines lw 1.2 lc rgb '#1f4fbf' title 'estimation error'\n";
    }
  s << "unset multiplot\n";
  return s.str();
}

std::string outputPlotScript(const std::string& csv, const std::string& png, const RunResult& run,
                             const std::vector<std::string>& outputs) {
  struct Drawn {
    std::string name;
    int truth;             // its truth column (1-based)
    bool scaleByReference;  // a diverged run whose log has a reference for it within the run
  };
  std::vector<Drawn> drawn;
  for (const auto& name : outputs) {
    const auto it = std::find(run.outputNames.begin(), run.outputNames.end(), name);
    if (it == run.outputNames.end()) continue;
    const auto j = static_cast<std::size_t>(it - run.outputNames.begin());
    // The uncorrected model runs the whole span: a finite RMSE of it means the reference has
    // values there, which gnuplot's stats needs (it stops the script on a column of NaN only).
    const bool referenced = j < run.outputsUncorrectedRmse.size() && std::isfinite(run.outputsUncorrectedRmse[j]);
    drawn.push_back({name, 2 + kHistoryColumnsPerDof * static_cast<int>(run.dofNames.size()) + 3 * static_cast<int>(j),
                     run.status == RunStatus::diverged && referenced});
  }
  if (drawn.empty()) return "";
  std::ostringstream s;
  s << "set terminal pngcairo size 1500," << drawn.size() * 380 + 60 << " noenhanced font ',10'\n"
    << "set encoding utf8\n"
    << "set output " << gnuplotString(png) << "\n"
    << "set datafile separator ','\n"
    << divergenceTime(csv, run) << "set multiplot layout " << drawn.size() << ",2 title "
    << gnuplotString(run.filter + " on " + run.sensorSet + " (" + run.model + ", " + toString(run.status) +
              (run.status == RunStatus::diverged ? " at step " + std::to_string(run.divergedAtStep) : "") +
              "): model outputs against the log's references")
    << "\n"
    << "set grid\nset xlabel 't (s, the log''s clock)'\nset bmargin 6\nset key bmargin horizontal center box opaque\n"
    << "set style fill transparent solid 0.25 noborder\n"
    << divergenceMarker(run);
  // A diverged run's axes follow the reference (its span on either side): the steps where the
  // estimate blew up would otherwise set the scale and flatten everything else.
  for (const auto& [name, truth, scaleByReference] : drawn) {
    const bool angle = name.size() > 4 && name.compare(name.size() - 4, 4, "_rad") == 0;
    const std::string k = angle ? "57.29577951308232*" : "";
    const std::string unit = outputLabel(name);
    const std::string e = std::to_string(truth + 1), sd = std::to_string(truth + 2), t = std::to_string(truth);
    if (scaleByReference)
      s << "stats " << gnuplotString(csv) << historyRows(run) << " using (" << k << "$" << t
        << ") name 'REFERENCE' nooutput\nSPAN = REFERENCE_max - REFERENCE_min\n"
        << "set yrange [REFERENCE_min - SPAN : REFERENCE_max + SPAN]\n";
    s << "set title " << gnuplotString(unit + ": estimate and measured") << "\nset ylabel " << gnuplotString(unit) << "\n"
      << "plot " << gnuplotString(csv) << historyRows(run) << " using 1:(" << k << "($" << e << "-2*$" << sd << ")):(" << k << "($" << e
      << "+2*$" << sd << ")) with filledcurves lc rgb '#4a90d9' title 'estimate ±2σ', " << gnuplotString(csv)
      << historyRows(run) << " using 1:(" << k << "$" << e << ") with lines lw 1 lc rgb '#1f4fbf' title 'estimate', "
      << gnuplotString(csv) << historyRows(run) << " using 1:(" << k << "$" << t
      << ") with lines lw 1 lc rgb '#d62728' title 'measured'\n"
      << (scaleByReference ? "set yrange [-SPAN : SPAN]\n" : "")
      // Only where the log has a reference (the band is NaN elsewhere), so a reference that covers
      // a segment of the run is drawn at the segment's scale.
      << "set title " << gnuplotString(unit + ": estimation error and the filter's ±2σ, where the log has a value")
      << "\n"
      << "plot " << gnuplotString(csv) << historyRows(run) << " using 1:(-2*" << k << "$" << sd << "+0*$" << t << "):(2*" << k
      << "$" << sd << "+0*$" << t << ") with filledcurves lc rgb '#4a90d9' title '±2σ of the filter', " << gnuplotString(csv)
      << historyRows(run) << " using 1:(" << k << "($" << e << "-$" << t
      << ")) with lines lw 1 lc rgb '#d62728' title 'estimate - measured'\n"
      << (scaleByReference ? "set autoscale y\n" : "");
  }
  s << "unset multiplot\n";
  return s.str();
}

std::string trackPlotScript(const std::string& csv, const std::string& png, const RunResult& run) {
  const auto& names = run.dofNames;
  const auto x = std::find(names.begin(), names.end(), "x");
  const auto y = std::find(names.begin(), names.end(), "y");
  if (x == names.end() || y == names.end()) return "";
  const int cx = 2 + kHistoryColumnsPerDof * static_cast<int>(x - names.begin());  // truth column of x
  const int cy = 2 + kHistoryColumnsPerDof * static_cast<int>(y - names.begin());
  std::ostringstream s;
  s << "set terminal pngcairo size 1200,900 noenhanced font ',10'\n"
    << "set output " << gnuplotString(png) << "\n"
    << "set datafile separator ','\n"
    << "set title " << gnuplotString("track on the ground: " + run.filter + " on " + run.sensorSet + " (" + run.model +
                              ", " + run.modelError + ", " + toString(run.status) + ")") << "\n"
    << "set grid\nset size ratio -1\nset xlabel 'x (m)'\nset ylabel 'y (m)'\nset key outside right top box opaque\n"
    << "plot " << gnuplotString(csv) << historyRows(run) << " using " << cx << ":" << cy << " with lines lw 2 lc rgb 'black' title 'truth', "
    << gnuplotString(csv) << historyRows(run) << " using " << cx + 2 << ":" << cy + 2
    << " with lines dt 2 lw 1.5 lc rgb '#2ca02c' title 'uncorrected model', "
    << gnuplotString(csv) << historyRows(run) << " using " << cx + 1 << ":" << cy + 1
    << " with lines lw 1.5 lc rgb '#1f4fbf' title 'estimate'\n";
  return s.str();
}

namespace {

/// One filter's point on one panel: the mean over the repetitions and, for the bar, the range
/// (a ±1 standard deviation bar reaches below zero on a log axis whenever the runs scatter widely).
struct CostPoint {
  std::vector<double> rmse, cost;
  double mean(const std::vector<double>& v) const {
    double sum = 0.0;
    for (const double x : v) sum += x;
    return sum / static_cast<double>(v.size());
  }
  double smallest(const std::vector<double>& v) const { return *std::min_element(v.begin(), v.end()); }
  double largest(const std::vector<double>& v) const { return *std::max_element(v.begin(), v.end()); }
};

/// The filters of a panel that no other beats in both cost and accuracy, by increasing cost.
std::vector<std::pair<double, double>> paretoFront(const std::map<int, CostPoint>& points) {
  std::vector<std::pair<double, double>> all;  // (cost, rmse)
  for (const auto& [f, p] : points) all.emplace_back(p.mean(p.cost), p.mean(p.rmse));
  std::sort(all.begin(), all.end());
  std::vector<std::pair<double, double>> front;
  for (const auto& point : all)
    if (front.empty() || point.second < front.back().second) front.push_back(point);
  return front;
}

}  // namespace

StudyPlot studyPlot(const Experiment& e, const std::vector<RunResult>& runs, const std::string& dataFile,
                    const std::string& png) {
  std::map<std::pair<int, int>, std::map<int, CostPoint>> panels;  // (model error, sensor set) → filter → point
  for (const auto& r : runs) {
    if (!r.done || r.status != RunStatus::ok || !r.usPerStep || !r.rmse) continue;
    auto& p = panels[{r.spec.modelError, r.spec.sensorSet}][r.spec.filter];
    p.rmse.push_back(r.rmse->position);
    p.cost.push_back(*r.usPerStep);
  }
  StudyPlot out;
  out.panels = static_cast<int>(panels.size());
  if (panels.empty()) return out;
  // Blocks panel·F + f (filter f of the panel, NaN where it has none), then one Pareto front per panel.
  const int filters = static_cast<int>(e.filters.size());
  std::ostringstream data, fronts;
  data << "# blocks: panel * " << filters << " + filter, then " << out.panels << " Pareto fronts; columns: filter, "
       << "µs per step (mean over repetitions), position RMSE (mean, smallest, largest over repetitions), repetitions\n";
  std::vector<std::string> titles;
  for (const auto& [key, points] : panels) {
    std::string title = e.sensorSets[static_cast<std::size_t>(key.second)].name;
    if (e.modelErrors.size() > 1) title += " / " + e.modelErrors[static_cast<std::size_t>(key.first)].name;
    titles.push_back(title);
    for (int f = 0; f < filters; ++f) {
      data << "# " << gnuplotString(title) << ", filter " << gnuplotString(e.filters[static_cast<std::size_t>(f)].name)
           << "\n" << f << ' ';
      const auto it = points.find(f);
      if (it == points.end()) data << "NaN NaN NaN NaN 0\n";
      else {
        const CostPoint& p = it->second;
        data << p.mean(p.cost) << ' ' << p.mean(p.rmse) << ' ' << p.smallest(p.rmse) << ' ' << p.largest(p.rmse)
             << ' ' << p.rmse.size() << '\n';
      }
      data << "\n\n";
    }
    fronts << "# " << gnuplotString(title) << ", Pareto front\n";
    for (const auto& [cost, rmse] : paretoFront(points)) fronts << cost << ' ' << rmse << '\n';
    fronts << "\n\n";
  }
  // The unit of the RMSE: the DOFs' one, or both when the mean mixes metres and radians.
  std::set<std::string> units;
  for (const auto& r : runs)
    for (const auto& dof : r.dofNames) units.insert(dofUnit(dof));
  const std::string unit = units.size() == 1 ? *units.begin() : "mean over DOFs in m and rad";
  out.data = data.str() + fronts.str();
  std::vector<bool> drawn(e.filters.size(), false);
  for (const auto& [key, points] : panels)
    for (const auto& [f, point] : points) drawn[static_cast<std::size_t>(f)] = true;
  out.script = studyPlotScript(e, titles, drawn, "position RMSE of the DOFs (" + unit + ")", dataFile, png);
  return out;
}

std::string studyPlotScript(const Experiment& e, const std::vector<std::string>& titles, const std::vector<bool>& drawn,
                            const std::string& ylabel, const std::string& dataFile, const std::string& png) {
  static const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                  "#17becf", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22"};
  const int pointTypes[] = {7, 5, 9, 11, 13, 15};
  const int filters = static_cast<int>(e.filters.size());
  const int n = static_cast<int>(titles.size());
  const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const int rows = (n + columns - 1) / columns;
  // The panels above, one legend for all of them in a strip below, tall enough for its rows (the
  // Pareto front's entry and one per filter, four to a row).
  const int keyColumns = std::min(filters + 1, 4), keyRows = (filters + 1 + keyColumns - 1) / keyColumns;
  const int legendPixels = 24 * keyRows + 70, heightPixels = 470 * rows + 70 + legendPixels;
  const double legend = static_cast<double>(legendPixels) / heightPixels, top = 1.0 - 50.0 / heightPixels;
  const double width = 1.0 / columns, height = (top - legend) / rows;
  std::ostringstream s;
  s << "set terminal pngcairo size " << std::max(960, 640 * columns) << "," << heightPixels
    << " noenhanced font ',10'\n"
    << "set encoding utf8\n"
    << "set output " << gnuplotString(png) << "\n"
    << "set multiplot title " << gnuplotString(e.name + ": accuracy against cost (lower left is better; points: means "
                                               "over the repetitions, bars: smallest to largest; dashed: Pareto "
                                               "front)") << "\n"
    << "set logscale xy\nset grid\nunset key\n"  // whole decades: a log axis shows no tick inside one
    << "set offsets graph 0.1, graph 0.1, graph 0.1, graph 0.1\n"
    << "set xlabel 'cost (µs per filter step)'\nset ylabel " << gnuplotString(ylabel) << "\n";
  for (int i = 0; i < n; ++i) {
    s << "set origin " << width * (i % columns) << "," << legend + height * (rows - 1 - i / columns) << "\n"
      << "set size " << width << "," << height << "\n"
      << "set title " << gnuplotString(titles[static_cast<std::size_t>(i)]) << "\nplot "
      << gnuplotString(dataFile) << " index " << n * filters + i
      << " using 1:2 with lines lw 1.5 dt 2 lc rgb '#555555' notitle";
    for (int f = 0; f < filters; ++f)
      s << ", " << gnuplotString(dataFile) << " index " << i * filters + f << " using 2:3:4:5 with yerrorbars pt "
        << pointTypes[f % 6] << " ps 1.6 lc rgb '" << colours[f % 10] << "' notitle";
    s << "\n";
  }
  // The legend: the same symbols at no data, in a panel without axes.
  s << "set origin 0,0\nset size 1," << legend << "\nunset title\nunset logscale\nunset border\nunset tics\n"
    << "unset xlabel\nunset ylabel\nunset grid\nset offsets 0,0,0,0\nset xrange [0:1]\nset yrange [0:1]\n"
    << "set key center center horizontal maxcols " << keyColumns << " maxrows " << keyRows
    << " box font ',10'\nplot NaN with lines lw 1.5 dt 2 lc rgb '#555555' "
       "title 'Pareto front'";
  for (int f = 0; f < filters; ++f)
    s << ", NaN with points pt " << pointTypes[f % 6] << " ps 1.6 lc rgb '" << colours[f % 10] << "' title "
      << gnuplotString(e.filters[static_cast<std::size_t>(f)].name +
                       (drawn[static_cast<std::size_t>(f)] ? "" : " (no run to the end: not drawn)"));
  s << "\nunset multiplot\n";
  return s.str();
}

std::vector<std::string> renderPlots(const std::string& gnuplot, const std::vector<std::string>& scripts,
                                     const std::string& folder, int jobs) {
  std::vector<std::string> errors(scripts.size());
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= scripts.size()) return;
      const std::string log = scripts[i] + ".log";
      posix_spawn_file_actions_t actions;
      posix_spawn_file_actions_init(&actions);
      posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
      posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
      posix_spawn_file_actions_addchdir_np(&actions, folder.c_str());
      std::vector<char*> argv{const_cast<char*>(gnuplot.c_str()), const_cast<char*>(scripts[i].c_str()), nullptr};
      // gnuplot gets no blocked signals, whatever the caller blocks (mbobs run receives its
      // termination signals in one thread): Ctrl-C stops it too.
      posix_spawnattr_t attributes;
      posix_spawnattr_init(&attributes);
      sigset_t none;
      sigemptyset(&none);
      posix_spawnattr_setsigmask(&attributes, &none);
      posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK);
      pid_t pid = 0;
      const int spawned = posix_spawn(&pid, gnuplot.c_str(), &actions, &attributes, argv.data(), environ);
      posix_spawnattr_destroy(&attributes);
      posix_spawn_file_actions_destroy(&actions);
      if (spawned != 0) {
        errors[i] = "cannot start " + gnuplot + ": " + std::strerror(spawned);
        continue;
      }
      int status = 0;
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::ifstream in(log);
        std::string first, line;
        while (std::getline(in, line))
          if (!line.empty()) first = line;  // gnuplot's last line says what went wrong
        errors[i] = "gnuplot failed on " + fs::path(scripts[i]).filename().string() +
                    (first.empty() ? "" : ": " + first);
      } else {
        std::error_code ec;
        fs::remove(log, ec);
      }
    }
  };
  const std::size_t threads = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, jobs)), scripts.size());
  std::vector<std::thread> pool;
  pool.reserve(threads);
  startThreads(pool, threads - 1, worker);  // and this thread
  worker();
  for (auto& thread : pool) thread.join();
  return errors;
}

}  // namespace mbobs::runner

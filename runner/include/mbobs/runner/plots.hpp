#pragma once
/// PNG plots drawn by gnuplot (a separate program: gnuplot-nox on Debian). Plots are optional:
/// without gnuplot the study runs and the report says that no plots were drawn.
///
///  - per run (repetition 0 of each cell): the estimation error (estimate − truth) of each DOF's
///    position, velocity and acceleration against time, with the filter's own ±2σ band about
///    zero (position and velocity), from the run's history CSV; a dashed red line where the run
///    diverged; a replayed log without truth: the estimate with its ±2σ band instead;
///  - per study: accuracy (position RMSE) against cost (µs per step), one point per filter with
///    error bars of one standard deviation over the repetitions, the Pareto front (the filters
///    no other beats in both), one panel per sensor set (and model error), one legend.
#include <string>
#include <vector>

#include "mbobs/runner/execution.hpp"
#include "mbobs/runner/experiment.hpp"

namespace mbobs::runner {

/// `text` as a gnuplot single-quoted string literal, the one way any text reaches a gnuplot
/// script: each control byte (0x00-0x1f, 0x7f) is written as the four characters \xNN and '
/// as U+2019 (gnuplot's escape '' is misread next to another quote, as in '''' or '''x), so
/// that no text can end the string or the line and start a command of its own (inside single
/// quotes gnuplot expands neither backquotes nor @macros, and \ is literal). The file names
/// given to it (history CSVs, PNGs) are slugs without quotes, so they pass unchanged.
std::string gnuplotString(const std::string& text);

/// The gnuplot program in PATH, or "" if there is none.
std::string findGnuplot();

/// The unit of a DOF for axis labels, by the convention of the models' coordinate names (SI:
/// radians for angles, metres for point coordinates): "rad" for theta*, phi*, psi*, yaw, pitch,
/// roll and names holding "angle", else "m".
std::string dofUnit(const std::string& dof);

/// A gnuplot script that draws `png` from the history CSV `csv` (see history.hpp).
std::string runPlotScript(const std::string& csv, const std::string& png, const RunResult& run);
/// For a run whose DOFs include "x" and "y" (a vehicle): the track on the ground, truth,
/// uncorrected model and estimate, y against x with equal scales. "" for other models.
std::string trackPlotScript(const std::string& csv, const std::string& png, const RunResult& run);

/// For a run with a reference of some model `outputs` (a log's "output_truth"): per output,
/// estimate ±2σ and the reference against time, and the error with ±2σ; angles ("_rad") in
/// degrees. "" if the run has none of them.
std::string outputPlotScript(const std::string& csv, const std::string& png, const RunResult& run,
                             const std::vector<std::string>& outputs);

/// The study plot: its data file (points per panel) and its script.
struct StudyPlot {
  std::string data;    ///< gnuplot data, one block per panel
  std::string script;  ///< reads `dataFile`, writes `png`
  int panels = 0;      ///< 0: nothing to draw (no run finished with a cost)
};
StudyPlot studyPlot(const Experiment& experiment, const std::vector<RunResult>& runs,
                    const std::string& dataFile, const std::string& png);
/// The script of studyPlot for panels titled `titles`, reading the blocks it writes; the legend
/// says which filters (`drawn` false) have no point anywhere.
std::string studyPlotScript(const Experiment& experiment, const std::vector<std::string>& titles,
                            const std::vector<bool>& drawn, const std::string& ylabel, const std::string& dataFile,
                            const std::string& png);

/// Runs `gnuplot script` for each script (in parallel, `jobs` at a time), in `folder`.
/// Returns one message per failed script ("" for a success), in order.
std::vector<std::string> renderPlots(const std::string& gnuplot, const std::vector<std::string>& scripts,
                                     const std::string& folder, int jobs);

}  // namespace mbobs::runner

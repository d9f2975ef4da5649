#pragma once
/// Writing a study folder: the study plot (if plots are on and gnuplot is there), then
/// results.json, results.csv, report.md and manifest.json, all into the staging folder of an
/// OutputFolder (the caller commits it). Shared by `mbobs run` and `mbobs merge`, so that a
/// merged folder is written exactly as an unsharded one.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mbobs/runner/execution.hpp"
#include "mbobs/runner/experiment.hpp"
#include "mbobs/runner/output_folder.hpp"
#include "mbobs/runner/report.hpp"
#include "mbobs/runner/results.hpp"

namespace mbobs::runner {

/// `context.studyPlot` and `context.plotNotes` are filled in here (plotNotes keeps what the
/// caller put there, e.g. per-run plot failures).
void writeStudyFiles(const OutputFolder& folder, const Experiment& experiment, const std::vector<RunResult>& runs,
                     const ResultsHeader& header, ReportContext context, const nlohmann::json& manifest,
                     const std::string& gnuplot, int jobs);

/// The relative path of the study plot in a results folder.
inline constexpr const char* kStudyPlot = "plots/accuracy-vs-cost.png";

}  // namespace mbobs::runner

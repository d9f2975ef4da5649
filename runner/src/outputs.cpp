#include "mbobs/runner/outputs.hpp"

#include "mbobs/runner/plots.hpp"

namespace mbobs::runner {

void writeStudyFiles(const OutputFolder& folder, const Experiment& e, const std::vector<RunResult>& runs,
                     const ResultsHeader& header, ReportContext context, const nlohmann::json& manifest,
                     const std::string& gnuplot, int jobs) {
  if (e.output.plots && !gnuplot.empty()) {
    // The data and script stay beside the plot (paths relative to plots/), to re-plot.
    const auto plot = studyPlot(e, runs, "accuracy-vs-cost.dat", "accuracy-vs-cost.png");
    if (plot.panels > 0) {
      folder.write("plots/accuracy-vs-cost.dat", plot.data);
      folder.write("plots/accuracy-vs-cost.gp", plot.script);
      const auto errors = renderPlots(gnuplot, {(folder.staging() / "plots/accuracy-vs-cost.gp").string()},
                                      (folder.staging() / "plots").string(), jobs);
      if (errors.front().empty()) context.studyPlot = kStudyPlot;
      else context.plotNotes.push_back("The accuracy-against-cost plot failed: " + errors.front());
    } else {
      context.plotNotes.push_back("No accuracy-against-cost plot: no run finished with a cost.");
    }
  } else if (e.output.plots) {
    context.plotNotes.push_back("No plots: gnuplot was not found (Debian: apt-get install gnuplot-nox).");
  } else {
    context.plotNotes.push_back("Plots are off in the experiment (\"output\": {\"plots\": false}).");
  }
  // Text from outside JSON (the command line in the manifest, file names and plugin messages in
  // the runs) may hold bytes that are not UTF-8: written as U+FFFD rather than refused (the
  // library would throw type_error 316 and lose the study).
  const auto replace = nlohmann::json::error_handler_t::replace;
  folder.write("results.json", resultsToJson(header, runs).dump(2, ' ', false, replace) + "\n");
  folder.write("results.csv", resultsCsv(runs));
  folder.write("report.md", reportMarkdown(e, runs, context));
  folder.write("manifest.json", manifest.dump(2, ' ', false, replace) + "\n");
}

}  // namespace mbobs::runner

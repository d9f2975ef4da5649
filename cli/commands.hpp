#pragma once
/// The subcommands of the mbobs program. Each add*Command registers its options on the
/// parent CLI::App and returns what to run once the command line has been parsed.
///
/// A command reports failure by throwing: mbobs::InputError for anything the user got wrong
/// (exit code 2), any other exception for a run that failed (exit code 1); see main.cpp.
#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace mbobs::cli {

/// Exit codes of the program (documented in `mbobs --help` and README.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitRunFailed = 1;
inline constexpr int kExitBadInput = 2;

struct Command {
  CLI::App* app = nullptr;     ///< the subcommand, to tell whether it was given
  std::function<int()> run;    ///< returns the exit code
};

/// `mbobs simulate MODEL ...`: forward simulation of a model plugin, written as CSV.
Command addSimulateCommand(CLI::App& parent);
/// `mbobs plugins`: every plugin found, and the libraries that were skipped.
Command addPluginsCommand(CLI::App& parent);
/// `mbobs estimate MODEL --filter NAME --sensors SPEC...`: one filter on the reference protocol.
Command addEstimateCommand(CLI::App& parent);
/// `mbobs run FILE.json --out DIR`: a whole study from an experiment file (runner/).
Command addRunCommand(CLI::App& parent);
/// `mbobs tune FILE.json --filter NAME --sensor-set SET --out DIR`: a filter's noise searched.
Command addTuneCommand(CLI::App& parent);
/// `mbobs validate FILE.json...`: checks experiment files without running them.
Command addValidateCommand(CLI::App& parent);
/// `mbobs merge DIR... --out DIR`: combines shard folders of `mbobs run --shard K/N`.
Command addMergeCommand(CLI::App& parent);
/// `mbobs schema [--out FILE]`: the JSON Schema of experiment files, plugin parameters included.
Command addSchemaCommand(CLI::App& parent);
/// `mbobs record-log FILE.json --out LOG.csv`: an experiment's truth and readings as a log.
Command addRecordLogCommand(CLI::App& parent);

/// A command stopped by signal N exits kExitSignalBase + N (130 for SIGINT), as a shell reports it.
inline constexpr int kExitSignalBase = 128;

/// The command line as given (for manifests); set by main().
void setCommandLine(int argc, char** argv);
const std::vector<std::string>& commandLine();

}  // namespace mbobs::cli

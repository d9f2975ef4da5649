// The mbobs command-line program: parses the command line (CLI11), points the plugin
// registry at the folders given, runs one subcommand and turns every error into a one-line
// message on stderr and an exit code (0 ok, 1 run failed, 2 bad input or usage).
#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "option_values.hpp"
#include "mbobs/error.hpp"
#include "mbobs/json_reader.hpp"
#include "mbobs/registry.hpp"
#include "mbobs/text.hpp"

#ifndef MBOBS_VERSION
#define MBOBS_VERSION "unknown"
#endif

namespace {

using namespace mbobs::cli;

/// One line, whatever the message holds: line breaks and tabs become spaces, other control
/// bytes \xNN, so that a name from an input cannot send escape sequences to the terminal.
std::string oneLine(std::string message) {
  for (char& c : message)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  return mbobs::escapeControlBytes(message);
}

void reportError(const std::string& message) {
  std::fprintf(stderr, "mbobs: error: %s\n", oneLine(message).c_str());
}

/// The command line as the user would write it for help: "mbobs" or "mbobs simulate".
std::string helpCommand(const CLI::App& app) {
  const auto selected = app.get_subcommands();
  return selected.empty() ? "mbobs --help" : "mbobs " + selected.front()->get_name() + " --help";
}

/// The long options ("--out") of `app`, and of the subcommand given if any.
std::vector<std::string> longOptions(CLI::App& app) {
  std::vector<std::string> names;
  const auto add = [&](const CLI::App& from) {
    for (const CLI::Option* option : from.get_options())
      for (const auto& name : option->get_lnames()) names.push_back("--" + name);
  };
  add(app);
  for (const CLI::App* command : app.get_subcommands()) add(*command);
  return names;
}

/// "; did you mean 'WORD'?" for the nearest of `candidates`, or "".
std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string nearest = mbobs::JsonReader::nearest(word, candidates);
  return nearest.empty() ? "" : "; did you mean '" + nearest + "'?";
}

/// The program's own options, help footer and error format; --plugins into `pluginFolders`.
void configureMainApp(CLI::App& app, std::vector<std::string>& pluginFolders) {
  app.set_version_flag("--version", "mbobs " MBOBS_VERSION);
  app.require_subcommand(0, 1);  // none is reported below, with the commands available
  app.fallthrough();  // global options may also follow the subcommand
  app.add_option("--plugins", pluginFolders,
                 "Folder to search for plugin libraries (*.so), ahead of $MBOBS_PLUGIN_PATH "
                 "and the installed and build-tree plugin folders; repeatable, the first "
                 "given is searched first")
      ->type_name("DIR")
      ->allow_extra_args(false)  // one folder per --plugins: `--plugins DIR simulate` works
      ->check(CLI::Validator(CLI::ExistingDirectory).description(""));
  app.footer(
      "Environment:\n"
      "  MBOBS_PLUGIN_PATH  colon-separated plugin folders, searched after --plugins\n"
      "Exit codes:\n"
      "  0 success, 1 the run failed (numerical failure, a plugin error),\n"
      "  2 bad input or usage (unknown option, model or formulation, invalid value,\n"
      "    unreadable or unwritable file, an output that cannot be written),\n"
      "  128 + N stopped by signal N (130 Ctrl-C, 143 SIGTERM, 129 SIGHUP)\n"
      "Run `mbobs <command> --help` for the options of a command.");
  app.failure_message([](const CLI::App* parser, const CLI::Error& e) {
    return "mbobs: error: " + oneLine(e.what()) + " (see `" + helpCommand(*parser) + "`)\n";
  });
}

/// Reports an unknown command (the first extra argument, when no command was parsed), with a
/// did-you-mean; true if there was one.
bool reportUnknownCommand(const CLI::App& app, const std::vector<Command>& commands) {
  const auto extras = app.remaining();
  if (!app.get_subcommands().empty() || extras.empty() || extras.front().rfind('-', 0) == 0)
    return false;
  std::string names;
  std::vector<std::string> list;
  for (const auto& command : commands) {
    names += (names.empty() ? "" : ", ") + command.app->get_name();
    list.push_back(command.app->get_name());
  }
  reportError("unknown command '" + extras.front() + "'" + didYouMean(extras.front(), list) + "; commands: " +
              names + " (see `mbobs --help`)");
  return true;
}

/// Reports the arguments nobody took (an option's typo gets a did-you-mean); true if any.
bool reportExtras(CLI::App& app) {
  const auto extras = app.remaining();
  if (extras.empty()) return false;
  std::string list;
  for (const auto& extra : extras) list += (list.empty() ? "'" : ", '") + extra + "'";
  const std::string& first = extras.front();
  const std::string option = first.substr(0, first.find('='));
  const std::string suggestion = option.rfind("--", 0) == 0 ? didYouMean(option, longOptions(app)) : "";
  reportError("unexpected argument" + std::string(extras.size() > 1 ? "s " : " ") + list + suggestion +
              " (see `" + helpCommand(app) + "`)");
  return true;
}

int run(int argc, char** argv) {
  CLI::App app(
      "mbobs " MBOBS_VERSION
      ": state observers (Kalman filters) on multibody models. Models, sensors and filters "
      "are plugins found at run time.",
      "mbobs");
  std::vector<std::string> pluginFolders;
  configureMainApp(app, pluginFolders);
  setCommandLine(argc, argv);
  const std::vector<Command> commands{addSimulateCommand(app), addEstimateCommand(app),
                                      addRunCommand(app),      addTuneCommand(app),
                                      addValidateCommand(app),
                                      addMergeCommand(app),    addRecordLogCommand(app),
                                      addPluginsCommand(app),  addSchemaCommand(app)};
  refuseEmptyValues(app);
  // Set after the subcommands exist so they do not inherit it: an unknown option of a
  // subcommand falls through to here and is reported below, as is an unknown command.
  app.allow_extras();

  if (argc <= 1) {  // nothing asked: say what can be
    std::fputs(app.help().c_str(), stdout);
    return kExitOk;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // `mbobs frobnicate --help` is an unknown command, not a request for the main help.
    if (e.get_exit_code() == 0 && reportUnknownCommand(app, commands)) return kExitBadInput;
    const int code = app.exit(e);  // prints help, the version or the error
    return code == 0 ? kExitOk : kExitBadInput;
  }
  if (reportUnknownCommand(app, commands)) return kExitBadInput;
  if (reportExtras(app)) return kExitBadInput;

  // Prepend in reverse, so the first --plugins ends up searched first.
  auto& registry = mbobs::PluginRegistry::instance();
  for (auto it = pluginFolders.rbegin(); it != pluginFolders.rend(); ++it)
    registry.addSearchPath(*it);

  for (const auto& command : commands)
    if (command.app->parsed()) return command.run();
  reportError("no command given (see `mbobs --help`)");
  return kExitBadInput;
}

}  // namespace

/// What was printed on stdout must have reached it: a full disk or a closed pipe behind stdout
/// is an unwritable output (exit code 2), not a success.
int checkedStdout(int code) {
  const bool failed = std::fflush(stdout) != 0 || std::ferror(stdout) != 0;
  const int error = errno;
  if (std::fclose(stdout) != 0 || failed) {
    reportError(std::string("writing to standard output failed: ") + std::strerror(failed ? error : errno));
    return code == kExitOk ? kExitBadInput : code;
  }
  return code;
}

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) would kill the process by SIGXFSZ; ignored, the write fails
  // with EFBIG and is reported as any failed write.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    return checkedStdout(run(argc, argv));
  } catch (const mbobs::InputError& e) {
    reportError(e.what());
    return kExitBadInput;
  } catch (const mbobs::Error& e) {
    reportError(e.what());
    return kExitRunFailed;
  } catch (const std::bad_alloc&) {
    reportError("out of memory (the input asks for more memory than there is: a longer duration, a larger model "
                "or more runs than fit)");
    return kExitRunFailed;
  } catch (const std::exception& e) {
    reportError(std::string("unexpected failure: ") + e.what());
    return kExitRunFailed;
  } catch (...) {
    reportError("unexpected failure (an exception that is not a std::exception)");
    return kExitRunFailed;
  }
}

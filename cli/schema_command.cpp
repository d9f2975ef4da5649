// `mbobs schema [--out FILE]`: the JSON Schema of the experiment format, with the parameters of
// every plugin found (runner/experiment_schema.hpp), for editors that complete and check JSON.
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "output_file.hpp"
#include "mbobs/registry.hpp"
#include "mbobs/runner/experiment_schema.hpp"

namespace mbobs::cli {
namespace {

int writeSchema(const std::string& out) {
  const std::string text = runner::experimentSchema(PluginRegistry::instance().plugins()).dump(2) + "\n";
  if (out.empty() || out == "-") {
    std::fputs(text.c_str(), stdout);
    return kExitOk;
  }
  OutputFile file(out, OutputFile::Existing::replace);
  std::fputs(text.c_str(), file.stream());
  file.commit();
  std::printf("wrote %s\n", out.c_str());
  return kExitOk;
}

}  // namespace

Command addSchemaCommand(CLI::App& parent) {
  auto out = std::make_shared<std::string>();
  auto* app = parent.add_subcommand(
      "schema",
      "Write the JSON Schema (draft-07) of experiment files, with the parameters every plugin found "
      "declares, for editors to complete and check experiments (e.g. VS Code's json.schemas)");
  app->add_option("--out", *out, "The file to write (default: standard output)")->type_name("FILE");
  return {app, [out] { return writeSchema(*out); }};
}

}  // namespace mbobs::cli

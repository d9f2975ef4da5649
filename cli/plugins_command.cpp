#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "mbobs/json_reader.hpp"
#include "mbobs/parameters.hpp"
#include "mbobs/registry.hpp"

namespace mbobs::cli {
namespace {

/// Width on a terminal: UTF-8 code points (descriptions may hold "θ" or "→").
std::size_t displayWidth(const std::string& s) {
  std::size_t width = 0;
  for (const unsigned char c : s)
    if ((c & 0xC0u) != 0x80u) ++width;
  return width;
}

void printTable(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> widths;
  for (const auto& row : rows)
    for (std::size_t j = 0; j < row.size(); ++j) {
      if (widths.size() <= j) widths.push_back(0);
      widths[j] = std::max(widths[j], displayWidth(row[j]));
    }
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t j = 0; j < row.size(); ++j) {
      line += row[j];
      if (j + 1 < row.size()) line += std::string(widths[j] - displayWidth(row[j]) + 2, ' ');
    }
    std::printf("%s\n", line.c_str());
  }
}

int listPlugins() {
  auto& registry = PluginRegistry::instance();
  const auto plugins = registry.plugins();
  const auto problems = registry.problems();
  if (plugins.empty()) {
    std::printf("no plugins found\n");
  } else {
    std::vector<std::vector<std::string>> rows{{"KIND", "NAME", "VERSION", "DESCRIPTION", "FILE"}};
    for (const auto& p : plugins)
      rows.push_back({toString(p.kind), p.name, p.version, p.description, p.file});
    printTable(rows);
  }
  std::printf("\nsearched, in order:\n");
  for (const auto& folder : registry.searchPaths()) {
    std::error_code ec;
    const bool present = std::filesystem::is_directory(folder, ec);
    std::printf("  %s%s\n", folder.c_str(), present ? "" : "  (missing)");
  }
  if (!problems.empty()) {
    std::printf("\nskipped libraries (%zu):\n", problems.size());
    for (const auto& problem : problems) std::printf("  %s\n", problem.c_str());
  }
  return kExitOk;
}

/// A default as people read it: the JSON text, "required" or "—".
std::string defaultText(const ParameterDeclaration& p) {
  if (p.fallback[0] != '\0') return p.fallback;
  const std::string range = p.range;
  return range.rfind("required", 0) == 0 ? "required" : "—";
}

/// The default of `key` per model ("fourbar 0.09; fivebar 0.55; other models 3.05"), or "" if the
/// plugin has no model-dependent default for it.
std::string defaultsPerModel(const nlohmann::json& perModel, const std::string& key) {
  std::string out, shared;
  bool differ = false;
  const auto add = [&](const std::string& model, const nlohmann::json& values) {
    if (!values.contains(key)) return;
    const std::string value = values[key].dump();
    if (shared.empty()) shared = value;
    differ = differ || value != shared;
    out += (out.empty() ? "" : "; ") + model + " " + value;
  };
  for (const auto& [model, values] : perModel.items())
    if (model != "*") add(model, values);
  if (perModel.contains("*")) add("other models", perModel["*"]);  // last: the fallback
  return differ ? out : shared;
}

void describePlugin(const PluginInfo& p) {
  std::printf("%s %s %s: %s\n  %s\n\n", toString(p.kind), p.name.c_str(), p.version.c_str(), p.description.c_str(),
              p.file.c_str());
  if (p.parameters.count == 0) {
    std::printf("  declares no parameters (it reads them undeclared; see its documentation)\n");
    return;
  }
  const nlohmann::json perModel = p.defaultsPerModel != nullptr ? p.defaultsPerModel() : nlohmann::json::object();
  std::vector<std::vector<std::string>> rows{{"KEY", "UNIT", "DEFAULT", "ALLOWED", "MEANING"}};
  for (const auto& d : p.parameters) {
    const std::string perModelDefault = defaultsPerModel(perModel, d.key);
    rows.push_back({d.key, d.unit[0] != '\0' ? d.unit : "—", perModelDefault.empty() ? defaultText(d) : perModelDefault,
                    describeRange(d), d.meaning});
  }
  printTable(rows);
}

int describePlugins(const std::string& name) {
  const auto plugins = PluginRegistry::instance().plugins();
  std::vector<std::string> names;
  int found = 0;
  for (const auto& p : plugins) {
    names.push_back(p.name);
    if (p.name != name) continue;
    if (found++ > 0) std::printf("\n");
    describePlugin(p);
  }
  if (found > 0) return kExitOk;
  const std::string nearest = JsonReader::nearest(name, names);
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw InputError("--describe: no plugin named '" + name + "'" +
                   (nearest.empty() ? "" : "; did you mean '" + nearest + "'?") + " (plugins: " + list + ")");
}

}  // namespace

Command addPluginsCommand(CLI::App& parent) {
  auto* app = parent.add_subcommand(
      "plugins",
      "List every plugin found (kind, name, version, description, file), the folders "
      "searched, and the libraries that were skipped with the reason; with --describe, every "
      "parameter of one plugin");
  auto name = std::make_shared<std::string>();
  app->add_option("--describe", *name,
                  "Print every parameter of the plugin NAME (a model, sensor or filter): key, unit, default "
                  "(per model where it depends on it), allowed values and meaning")
      ->type_name("NAME");
  return {app, [name] { return name->empty() ? listPlugins() : describePlugins(*name); }};
}

}  // namespace mbobs::cli

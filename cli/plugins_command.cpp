#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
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

int runPlugins() {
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

}  // namespace

Command addPluginsCommand(CLI::App& parent) {
  auto* app = parent.add_subcommand(
      "plugins",
      "List every plugin found (kind, name, version, description, file), the folders "
      "searched, and the libraries that were skipped with the reason");
  return {app, [] { return runPlugins(); }};
}

}  // namespace mbobs::cli

#pragma once
/// Finds, loads and keeps the plugin libraries (Boost.DLL), and creates models, sensors and
/// filters by name. Libraries are loaded with immediate binding and never unloaded: objects
/// they created may live until the process ends.
///
/// Search order: folders given with addSearchPath (the CLI's --plugins), then the
/// colon-separated MBOBS_PLUGIN_PATH, then <executable dir>/../lib/mbobs/plugins, then the
/// install prefix's plugin folder, then the build tree's plugin folder. The last two are
/// compiled in and searched only by the core library of their own tree (an installed core
/// never loads build-tree plugins, a build-tree core never loads installed ones).
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "mbobs/filter.hpp"
#include "mbobs/model.hpp"
#include "mbobs/plugin.hpp"
#include "mbobs/sensor.hpp"

namespace mbobs {

struct PluginInfo {
  PluginKind kind;
  std::string name;
  std::string version;
  std::string description;
  std::string file;  ///< absolute path of the library
  ParameterList parameters;  ///< what the plugin declares (PluginDescriptor::parameters)
  nlohmann::json (*defaultsPerModel)() = nullptr;
};

class MBOBS_VISIBLE PluginRegistry {
public:
  /// The process-wide registry (created on first use, destroyed never).
  static PluginRegistry& instance();

  /// Prepend a folder to the search path (ahead of every folder, also those added before).
  /// Call it before the first lookup: a folder added later is searched at the next lookup,
  /// but plugins loaded already keep their place (the first of a name wins).
  void addSearchPath(const std::string& folder);
  std::vector<std::string> searchPaths() const;
  /// Load every library in the search path that is not loaded yet. A library that is not a
  /// plugin is skipped (and listed in problems()); a plugin of another ABI version is refused.
  void discover();
  /// Load one library explicitly; throws PluginError with the reason (not a plugin, wrong ABI).
  PluginInfo load(const std::string& file);
  /// Every plugin found, sorted by kind then name.
  std::vector<PluginInfo> plugins();
  /// Libraries skipped during discovery, with the reason.
  std::vector<std::string> problems();

  /// Throw PluginError naming the available plugins of the kind and the folders searched if
  /// `name` is unknown; errors thrown by the plugin are rethrown as PluginError with its name.
  std::unique_ptr<Model> createModel(const std::string& name, const nlohmann::json& parameters);
  std::unique_ptr<Sensor> createSensor(const std::string& name, const Model& model,
                                       const nlohmann::json& parameters);
  std::unique_ptr<Filter> createFilter(const std::string& name);

  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

private:
  PluginRegistry();
  ~PluginRegistry();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mbobs

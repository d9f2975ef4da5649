#pragma once
/// The plugin ABI. Every plugin library exports one Boost.DLL alias, `mbobs_plugin`, a
/// function returning a pointer to a static PluginDescriptor. The host reads abiVersion
/// before anything else and refuses a library built for another version.
///
/// Objects created by a factory are destroyed through their virtual destructor, whose code
/// lives in the plugin: the registry therefore never unloads a library (see registry.hpp).
#include <memory>

#include <nlohmann/json_fwd.hpp>

#include "mbobs/error.hpp"
#include "mbobs/parameters.hpp"

namespace mbobs {

class Model;
class Sensor;
class Filter;

/// Bump whenever PluginDescriptor or an interface in core/include/mbobs changes layout.
inline constexpr int kPluginAbiVersion = 5;  // 2: spatial bodies, outputs, sensor reading hooks; 3: model inputs; 4: Model::hasSymmetricForceJacobians; 5: parameter declarations, Filter::tunableParameters

enum class PluginKind : int { model = 1, sensor = 2, filter = 3 };
MBOBS_VISIBLE const char* toString(PluginKind kind);

/// Creates a model from its parameters (a JSON object; omitted keys take the defaults).
using ModelFactory = std::unique_ptr<Model> (*)(const nlohmann::json& parameters);
/// Creates a sensor attached to `model` (the parameters name the body or coordinate).
using SensorFactory = std::unique_ptr<Sensor> (*)(const Model& model,
                                                  const nlohmann::json& parameters);
/// Creates an uninitialised filter; Filter::initialize gives it the model and sensors.
using FilterFactory = std::unique_ptr<Filter> (*)();

struct PluginDescriptor {
  int abiVersion;           ///< must be the first member: read before anything else
  PluginKind kind;
  const char* name;         ///< the name users write ("errorEKF", "fourbar", "gyroscope")
  const char* version;      ///< the plugin's own version, free form ("1.0.0")
  const char* description;  ///< one line
  ModelFactory createModel;    ///< set for kind == model, else nullptr
  SensorFactory createSensor;  ///< set for kind == sensor, else nullptr
  FilterFactory createFilter;  ///< set for kind == filter, else nullptr
  /// Every key of the plugin's parameters (parameters.hpp), the same table its reading declares;
  /// empty for a plugin that declares none (then `--describe` and the schema say nothing of them).
  ParameterList parameters = {};
  /// Defaults that depend on the model, per model: {"<model name>": {"<key>": value, ...}, ...,
  /// "*": {...} for any other model}; nullptr if no default depends on the model.
  nlohmann::json (*defaultsPerModel)() = nullptr;
};

using PluginEntryPoint = const PluginDescriptor*();
inline constexpr const char* kPluginEntryPointName = "mbobs_plugin";

}  // namespace mbobs

#pragma once
/// Internal to the core library (not installed): wrappers around every object a plugin
/// creates. Each forwards all virtual methods of its interface and converts an exception
/// escaping the plugin into an mbobs error that names the plugin, so that a faulty plugin is
/// reported, never a crash or an anonymous std::exception.
///
/// Conversion rules (rethrowFromPlugin):
///  - PluginError passes unchanged (it already names a plugin);
///  - InputError and NumericalError keep their type, with "plugin '<name>': " prefixed, so a
///    bad parameter is still bad input (exit code 2) and a numerical failure still exit 1;
///  - anything else (std::exception or not) becomes a PluginError naming the plugin and the
///    method that threw.
#include <memory>
#include <string>
#include <utility>

#include "mbobs/filter.hpp"
#include "mbobs/model.hpp"
#include "mbobs/sensor.hpp"

#define MBOBS_INTERNAL __attribute__((visibility("hidden")))

namespace mbobs::detail {

/// Must be called from inside a catch block. `context` names what was running
/// ("Model::massMatrix"), or is empty for a factory.
[[noreturn]] MBOBS_INTERNAL void rethrowFromPlugin(const std::string& plugin,
                                                   const std::string& context);

/// Runs f(), converting exceptions as rethrowFromPlugin does.
template <class F>
decltype(auto) callPlugin(const std::string& plugin, const char* context, F&& f) {
  try {
    return std::forward<F>(f)();
  } catch (...) {
    rethrowFromPlugin(plugin, context);
  }
}

MBOBS_INTERNAL std::unique_ptr<Model> guardModel(std::unique_ptr<Model> model,
                                                 std::string plugin);
MBOBS_INTERNAL std::unique_ptr<Sensor> guardSensor(std::unique_ptr<Sensor> sensor,
                                                   std::string plugin);
MBOBS_INTERNAL std::unique_ptr<Filter> guardFilter(std::unique_ptr<Filter> filter,
                                                   std::string plugin);

}  // namespace mbobs::detail

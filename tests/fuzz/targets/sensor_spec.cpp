// Fuzz target: the command-line sensor spec "<plugin>:<attach>[:<key>=<value>,...]".
#include <string>

#include <nlohmann/json.hpp>

#include "fuzz_targets.hpp"
#include "mbobs/error.hpp"
#include "mbobs/sensor_spec.hpp"

namespace mbobs_fuzz {
namespace {

void requireSpec(bool condition, const std::string& what) {
  if (!condition) throw Finding("sensor spec: " + what);
}

}  // namespace

Outcome sensorSpec(std::string_view input) {
  mbobs::SensorSpec spec;
  try {
    spec = mbobs::parseSensorSpec(std::string(input));
  } catch (const mbobs::InputError& e) {
    const std::string message = e.what();
    requireSpec(message.rfind("sensor spec ", 0) == 0, "a refusal that does not quote the spec: " + message);
    requireSpec(isOneLine(message), "a refusal of more than one line or with a control byte: " + message);
    return Outcome::rejected;
  }
  requireSpec(!spec.plugin.empty(), "an empty plugin name was accepted");
  requireSpec(spec.parameters.is_object(), "parameters that are not an object");
  const auto attach = spec.parameters.find("attach");
  requireSpec(attach != spec.parameters.end() && attach->is_string() && !attach->get<std::string>().empty(),
          "no attachment");
  // The parameters go to a plugin and into messages and manifests as JSON text.
  const std::string text = spec.parameters.dump();
  requireSpec(nlohmann::json::parse(text) == spec.parameters, "the parameters do not read back from their text");
  return Outcome::accepted;
}

}  // namespace mbobs_fuzz

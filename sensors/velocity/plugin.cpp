#include "velocity.hpp"
#include "velocity_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Sensor> create(const mbobs::Model& model, const nlohmann::json& parameters) {
  return std::make_unique<mbobs::sensors::Velocity>(model, parameters);
}
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::sensor, "velocity", "1.0.0",
      "Rate of one coordinate, e.g. a crank angular velocity (rad/s)",
      nullptr, &create, nullptr, mbobs::sensors::kVelocityParameters};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

#include "body_velocity.hpp"
#include "body_velocity_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Sensor> create(const mbobs::Model& model, const nlohmann::json& parameters) {
  return std::make_unique<mbobs::sensors::BodyVelocity>(model, parameters);
}
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::sensor, "body_velocity", "1.0.0",
      "Velocity (m/s) of a point of a spatial body in the body's axes (a car's vx, vy)",
      nullptr, &create, nullptr, mbobs::sensors::kBodyVelocityParameters};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

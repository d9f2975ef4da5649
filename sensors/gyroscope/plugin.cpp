#include "gyroscope.hpp"
#include "gyroscope_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Sensor> create(const mbobs::Model& model, const nlohmann::json& parameters) {
  return std::make_unique<mbobs::sensors::Gyroscope>(model, parameters);
}
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::sensor, "gyroscope", "1.0.0",
      "Angular velocity of a body from its two points (rad/s, counter-clockwise positive)",
      nullptr, &create, nullptr, mbobs::sensors::kGyroscopeParameters};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

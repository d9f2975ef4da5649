#include "wheel_encoder_parameters.hpp"
#include "mbobs/export_plugin.hpp"
#include "wheel_encoder.hpp"

namespace {
std::unique_ptr<mbobs::Sensor> create(const mbobs::Model& model, const nlohmann::json& parameters) {
  return std::make_unique<mbobs::sensors::WheelEncoder>(model, parameters);
}
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::sensor, "wheel_encoder", "1.0.0",
      "Hall-effect wheel angle: a coordinate counted in whole pulses of 2*pi/N (rad)",
      nullptr, &create, nullptr, mbobs::sensors::kWheelEncoderParameters};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

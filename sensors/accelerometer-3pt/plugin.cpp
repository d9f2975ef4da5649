#include "accelerometer_3pt.hpp"
#include "accelerometer_3pt_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Sensor> create(const mbobs::Model& model, const nlohmann::json& parameters) {
  return std::make_unique<mbobs::sensors::Accelerometer3pt>(model, parameters);
}
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::sensor, "accelerometer_3pt", "1.0.0",
      "Three-point accelerometer: a moving point's acceleration along a body's direction (m/s^2)",
      nullptr, &create, nullptr, mbobs::sensors::kAccelerometer3ptParameters};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

#include "accelerometer.hpp"
#include "accelerometer_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Sensor> create(const mbobs::Model& model, const nlohmann::json& parameters) {
  return std::make_unique<mbobs::sensors::Accelerometer>(model, parameters);
}
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::sensor, "accelerometer", "1.0.0",
      "One-axis accelerometer on a body: specific force along a body-fixed axis (m/s^2)",
      nullptr, &create, nullptr, mbobs::sensors::kAccelerometerParameters};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

#include "vehicle_parameter_declarations.hpp"
#include "mbobs/export_plugin.hpp"
#include "vehicle_model.hpp"

namespace {
std::unique_ptr<mbobs::Model> create(const nlohmann::json& parameters) {
  return std::make_unique<mbobs::vehicle::VehicleModel>(mbobs::vehicle::VehicleParameters::fromJson(parameters));
}
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion,
      mbobs::PluginKind::model,
      "vehicle",
      "1.0.0",
      "14-DOF car (chassis, guided suspensions, steered front knuckles, tyres on a terrain) driven by a "
      "maneuver CSV; natural + relative coordinates, n = 47",
      &create, nullptr, nullptr, mbobs::vehicle::kVehicleParameters};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

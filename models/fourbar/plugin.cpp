#include "fourbar.hpp"
#include "fourbar_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Model> create(const nlohmann::json& parameters) {
  return std::make_unique<mbobs::models::FourBar>(
      mbobs::models::FourBarParameters::fromJson(parameters));
}
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::model, "fourbar", "1.0.0",
      "Four-bar linkage, natural coordinates + crank angle (reference FourBars1)",
      &create, nullptr, nullptr, mbobs::models::kFourBarParameters};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

#include "fivebar.hpp"
#include "fivebar_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Model> create(const nlohmann::json& parameters) {
  return std::make_unique<mbobs::models::FiveBar>(
      mbobs::models::FiveBarParameters::fromJson(parameters));
}
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion,
      mbobs::PluginKind::model,
      "fivebar",
      "1.0.0",
      "Five-bar linkage, natural coordinates + both crank angles (reference FiveBars1)",
      &create, nullptr, nullptr, mbobs::models::kFiveBarParameters};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

#include "nbar_chain_parameters.hpp"
#include "mbobs/export_plugin.hpp"
#include "nbar_chain.hpp"

namespace {
std::unique_ptr<mbobs::Model> create(const nlohmann::json& parameters) {
  return std::make_unique<mbobs::models::NBarChain>(
      mbobs::models::NBarChainParameters::fromJson(parameters));
}
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion,
      mbobs::PluginKind::model,
      "nbar-chain",
      "1.0.0",
      "N-bar closed chain of parallel rods (one DOF, \"links\" a parameter), natural coordinates",
      &create, nullptr, nullptr, mbobs::models::kNBarChainParameters};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

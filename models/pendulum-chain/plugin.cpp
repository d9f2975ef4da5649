#include "pendulum_chain_parameters.hpp"
#include "mbobs/export_plugin.hpp"
#include "pendulum_chain.hpp"

namespace {
std::unique_ptr<mbobs::Model> create(const nlohmann::json& parameters) {
  return std::make_unique<mbobs::models::PendulumChain>(
      mbobs::models::PendulumChainParameters::fromJson(parameters));
}
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion,
      mbobs::PluginKind::model,
      "pendulum-chain",
      "1.0.0",
      "Open N-link pendulum (N DOFs, \"links\" a parameter), natural coordinates + link angles",
      &create, nullptr, nullptr, mbobs::models::kPendulumChainParameters};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

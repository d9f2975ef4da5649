#include "dekf_projections.hpp"
#include "dekf_projections_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return std::make_unique<mbobs::filters::DekfProjections>(); }
nlohmann::json defaults() { return mbobs::filters::noiseDefaultsPerModel("DEKFprojections"); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "DEKFprojections", "1.0.0",
      "Discrete EKF on [q; q̇] with weighted projections onto the constraints "
      "(toolbox: mbeEstimatorDEKFprojections)",
      nullptr, nullptr, &create, mbobs::filters::kDekfProjectionsParameters, &defaults};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

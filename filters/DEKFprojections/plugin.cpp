#include "dekf_projections.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return std::make_unique<mbobs::filters::DekfProjections>(); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "DEKFprojections", "1.0.0",
      "Discrete EKF on [q; q̇] with weighted projections onto the constraints "
      "(toolbox: mbeEstimatorDEKFprojections)",
      nullptr, nullptr, &create};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

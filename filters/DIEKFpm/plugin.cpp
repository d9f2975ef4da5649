#include "diekf_pm.hpp"
#include "diekf_pm_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return std::make_unique<mbobs::filters::DiekfPm>(); }
nlohmann::json defaults() { return mbobs::filters::noiseDefaultsPerModel("DIEKFpm"); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "DIEKFpm", "1.0.0",
      "Discrete iterated EKF on [q; q̇] with the constraints as perfect measurements "
      "(toolbox: mbeEstimatorDIEKF_pm)",
      nullptr, nullptr, &create, mbobs::filters::kDiekfPmParameters, &defaults};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

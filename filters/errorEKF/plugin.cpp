#include "error_ekf.hpp"
#include "error_ekf_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return std::make_unique<mbobs::filters::ErrorEkf>(); }
nlohmann::json defaults() { return mbobs::filters::noiseDefaultsPerModel("errorEKF"); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "errorEKF", "1.0.0",
      "Indirect error-state EKF on the manifold, ALI3-P prediction "
      "(toolbox: mbeEstimatorIncrManifold)",
      nullptr, nullptr, &create, mbobs::filters::kErrorEkfParameters, &defaults};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

#include "error_ekf_fe.hpp"
#include "error_ekf_fe_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return std::make_unique<mbobs::filters::ErrorEkfFe>(); }
nlohmann::json defaults() { return mbobs::filters::noiseDefaultsPerModel("errorEKF_FE"); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "errorEKF_FE", "1.0.0",
      "errorEKF with force estimation: acceleration error accumulated as a generalized force "
      "(toolbox: mbeEstimatorIncrManifold_ace_full_jac)",
      nullptr, nullptr, &create, mbobs::filters::kErrorEkfFeParameters, &defaults};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

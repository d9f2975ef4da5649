#include "error_ekf_ej.hpp"
#include "error_ekf_ej_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() {
  return std::make_unique<mbobs::filters::ErrorEkf>(mbobs::filters::errorEkfEj());
}
nlohmann::json defaults() { return mbobs::filters::noiseDefaultsPerModel("errorEKF_EJ"); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "errorEKF_EJ", "1.0.0",
      "errorEKF with the exact transition Jacobian at every step: errorEKF with \"transition\": \"exact\" "
      "(toolbox: mbeEstimatorIncrManifold_full_jac)",
      nullptr, nullptr, &create, mbobs::filters::kErrorEkfEjParameters, &defaults};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

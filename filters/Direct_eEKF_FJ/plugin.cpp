#include "direct_eekf_fj.hpp"
#include "error_ekf_ej_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() {
  return std::make_unique<mbobs::filters::ErrorEkf>(mbobs::filters::directEekfFj());
}
nlohmann::json defaults() { return mbobs::filters::noiseDefaultsPerModel("Direct_eEKF_FJ"); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "Direct_eEKF_FJ", "1.0.0",
      "Direct twin of errorEKF_EJ: absolute state [z; zp], the same F, P, H and K "
      "(toolbox: mbeEstimatorDirect_eEKF_FJ)",
      nullptr, nullptr, &create, mbobs::filters::kErrorEkfEjParameters, &defaults};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

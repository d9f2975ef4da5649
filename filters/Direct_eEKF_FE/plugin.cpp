#include "direct_eekf_fe.hpp"
#include "error_ekf_fe_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return mbobs::filters::makeDirectEekfFe(); }
nlohmann::json defaults() { return mbobs::filters::noiseDefaultsPerModel("Direct_eEKF_FE"); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "Direct_eEKF_FE", "1.0.0",
      "Direct twin of errorEKF_FE: absolute state [z; zp; zpp], the same F, P, H and K "
      "(toolbox: mbeEstimatorDirect_eEKF_FE)",
      nullptr, nullptr, &create, mbobs::filters::kErrorEkfFeParameters, &defaults};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

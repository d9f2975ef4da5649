#include "cekf_tr.hpp"
#include "cekf_tr_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return std::make_unique<mbobs::filters::CekfTr>(); }
nlohmann::json defaults() { return mbobs::filters::noiseDefaultsPerModel("CEKF_TR"); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "CEKF_TR", "1.0.0",
      "Continuous-time EKF with the trapezoidal Riccati step inside the Newton iteration "
      "(toolbox: mbeEstimatorCEKF_TR)",
      nullptr, nullptr, &create, mbobs::filters::kCekfTrParameters, &defaults};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

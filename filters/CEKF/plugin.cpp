#include "cekf.hpp"
#include "cekf_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return std::make_unique<mbobs::filters::Cekf>(); }
nlohmann::json defaults() { return mbobs::filters::noiseDefaultsPerModel("CEKF"); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "CEKF", "1.0.0",
      "Continuous-time EKF, trapezoidal rule with Newton iterations, matrix-R dynamics "
      "(toolbox: mbeEstimatorCEKF)",
      nullptr, nullptr, &create, mbobs::filters::kCekfParameters, &defaults};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

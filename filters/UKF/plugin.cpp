#include "ukf_parameters.hpp"
#include "mbobs/export_plugin.hpp"
#include "ukf.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return std::make_unique<mbobs::filters::Ukf>(); }
nlohmann::json defaults() { return mbobs::filters::noiseDefaultsPerModel("UKF"); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "UKF", "1.0.0",
      "Unscented KF on the independent coordinates, Lagrange-Baumgarte + trapezoidal sigma "
      "points (toolbox: mbeEstimatorUKF)",
      nullptr, nullptr, &create, mbobs::filters::kUkfParameters, &defaults};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

#include "dekf.hpp"
#include "dekf_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return std::make_unique<mbobs::filters::Dekf>(); }
nlohmann::json defaults() { return mbobs::filters::noiseDefaultsPerModel("DEKF"); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "DEKF", "1.0.0",
      "Discrete EKF on the independent coordinates, forward-Euler prediction "
      "(toolbox: mbeEstimatorDEKF)",
      nullptr, nullptr, &create, mbobs::filters::kDekfParameters, &defaults};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

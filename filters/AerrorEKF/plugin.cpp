#include "aerror_ekf.hpp"
#include "aerror_ekf_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return mbobs::filters::makeAerrorEkf(); }
nlohmann::json defaults() { return mbobs::filters::noiseDefaultsPerModel("AerrorEKF"); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "AerrorEKF", "1.0.0",
      "errorEKF_FE with its plant noise re-estimated from the corrections over a window of updates "
      "(toolbox: mbeEstimatorIncrManifold_AerrorEKF)",
      nullptr, nullptr, &create, mbobs::filters::kAerrorEkfParameters, &defaults};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

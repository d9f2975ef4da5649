#include "aerror_ekf.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return mbobs::filters::makeAerrorEkf(); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "AerrorEKF", "1.0.0",
      "errorEKF_FE with its plant noise re-estimated from the corrections over a window of updates "
      "(toolbox: mbeEstimatorIncrManifold_AerrorEKF)",
      nullptr, nullptr, &create};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

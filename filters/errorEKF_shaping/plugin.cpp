#include "error_ekf_shaping.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return mbobs::filters::makeErrorEkfShaping(); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "errorEKF_shaping", "1.0.0",
      "errorEKF_FE with a coloured plant-noise state (shaping filter) and its adapted weights "
      "(toolbox: mbeEstimatorIncrManifold_errorEKF_shaping)",
      nullptr, nullptr, &create};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

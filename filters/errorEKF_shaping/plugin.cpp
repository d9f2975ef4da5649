#include "error_ekf_shaping.hpp"
#include "error_ekf_shaping_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return mbobs::filters::makeErrorEkfShaping(); }
nlohmann::json defaults() { return mbobs::filters::noiseDefaultsPerModel("errorEKF_shaping"); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "errorEKF_shaping", "1.0.0",
      "errorEKF_FE with a coloured plant-noise state (shaping filter) and its adapted weights "
      "(toolbox: mbeEstimatorIncrManifold_errorEKF_shaping)",
      nullptr, nullptr, &create, mbobs::filters::kErrorEkfShapingParameters, &defaults};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

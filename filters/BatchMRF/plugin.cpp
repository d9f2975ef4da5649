#include "batch_mrf.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return std::make_unique<mbobs::filters::BatchMrf>(); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "BatchMRF", "1.0.0",
      "Batch estimator over the whole run (Gauss-Newton / Levenberg-Marquardt on [z; ż; z̈] "
      "at every step), not a filter (toolbox: mbeEstimatorBatchMRF)",
      nullptr, nullptr, &create};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

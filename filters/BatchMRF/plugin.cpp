#include "batch_mrf.hpp"
#include "batch_mrf_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return std::make_unique<mbobs::filters::BatchMrf>(); }
// No default depends on the model (BatchMRF has no tuning-table entry).
nlohmann::json defaults() { return {{"*", nlohmann::json::object()}}; }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "BatchMRF", "1.0.0",
      "Batch estimator over the whole run (Gauss-Newton / Levenberg-Marquardt on [z; ż; z̈] "
      "at every step), not a filter (toolbox: mbeEstimatorBatchMRF)",
      nullptr, nullptr, &create, mbobs::filters::kBatchMrfParameters, &defaults};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

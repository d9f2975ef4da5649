#include "diekf_acc.hpp"
#include "diekf_acc_parameters.hpp"
#include "mbobs/export_plugin.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return std::make_unique<mbobs::filters::DiekfAcc>(); }
nlohmann::json defaults() { return mbobs::filters::noiseDefaultsPerModel("DIEKFacc"); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "DIEKFacc", "1.0.0",
      "Iterated EKF on [z; ż; z̈] with the model acceleration as a virtual sensor "
      "(toolbox: mbeEstimatorDIEKFacc)",
      nullptr, nullptr, &create, mbobs::filters::kDiekfAccParameters, &defaults};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

#include "sckf_parameters.hpp"
#include "mbobs/export_plugin.hpp"
#include "sckf.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return std::make_unique<mbobs::filters::Sckf>(); }
nlohmann::json defaults() { return mbobs::filters::noiseDefaultsPerModel("SCKF"); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "SCKF", "1.0.0",
      "Smoothly constrained KF on [q; q̇] with the constraints as decaying-noise measurements "
      "(toolbox: mbeEstimatorSCKF)",
      nullptr, nullptr, &create, mbobs::filters::kSckfParameters, &defaults};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

#include "mbobs/export_plugin.hpp"
#include "ssukf.hpp"
#include "ssukf_parameters.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return std::make_unique<mbobs::filters::Ssukf>(); }
nlohmann::json defaults() { return mbobs::filters::noiseDefaultsPerModel("SSUKF"); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "SSUKF", "1.0.0",
      "Unscented KF with the spherical simplex set (L + 2 sigma points, Julier 2003) on the "
      "independent coordinates, its points steppable on several threads",
      nullptr, nullptr, &create, mbobs::filters::kSsukfParameters, &defaults};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

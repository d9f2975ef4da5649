#include "mbobs/export_plugin.hpp"
#include "ssukf.hpp"

namespace {
std::unique_ptr<mbobs::Filter> create() { return std::make_unique<mbobs::filters::Ssukf>(); }
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "SSUKF", "1.0.0",
      "Unscented KF with the spherical simplex set (L + 2 sigma points, Julier 2003) on the "
      "independent coordinates, its points steppable on several threads",
      nullptr, nullptr, &create};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

#include "single_track_parameter_declarations.hpp"
#include "mbobs/export_plugin.hpp"
#include "single_track.hpp"

namespace {
std::unique_ptr<mbobs::Model> create(const nlohmann::json& parameters) {
  return std::make_unique<mbobs::single_track::SingleTrackModel>(
      mbobs::single_track::SingleTrackParameters::fromJson(parameters));
}
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion,
      mbobs::PluginKind::model,
      "single_track",
      "1.0.0",
      "Linear single-track (bicycle) car: one body in the plane on two axles with linear tyres, steered "
      "and fed a longitudinal acceleration from a log; spatial natural coordinates (body 'chassis'), n = 13",
      &create, nullptr, nullptr, mbobs::single_track::kSingleTrackParameters};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

#include "mbobs/export_plugin.hpp"
#include "mbobs/json_reader.hpp"
#include "planar_model.hpp"
#include "planar_parameters.hpp"

namespace {
std::unique_ptr<mbobs::Model> create(const nlohmann::json& parameters) {
  mbobs::JsonReader r(parameters, "planar parameters");
  r.declare(mbobs::models::planar::kPlanarParameters);
  if (!r.has("mechanism"))
    throw mbobs::InputError(r.locationOf("mechanism") +
                            ": missing required key (the path of a mechanism file, docs/mechanism-format.md)");
  const std::string path = r.string("mechanism", "");
  r.finish();
  return mbobs::models::planar::loadPlanarModel(path);
}
const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::model, "planar", "1.0.0",
      "Planar mechanism described by a mechanism file (natural coordinates)", &create, nullptr, nullptr, mbobs::models::planar::kPlanarParameters};
  return &descriptor;
}
}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

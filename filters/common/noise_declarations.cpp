#include "noise_declarations.hpp"

#include "demo_tuning.hpp"

namespace mbobs::filters {

nlohmann::json noiseDefaultsPerModel(const std::string& filter) {
  const DemoTuning& table = DemoTuning::shipped();
  nlohmann::json out = nlohmann::json::object();
  for (const auto& key : table.keys()) {
    nlohmann::json values = nlohmann::json::object();
    table.defaultsFor(filter, key).writeTo(values);
    out[key] = values;
  }
  nlohmann::json others = nlohmann::json::object();
  NoiseParameters::classDefaults().writeTo(others);
  out["*"] = others;
  return out;
}

}  // namespace mbobs::filters

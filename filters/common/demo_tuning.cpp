#include "demo_tuning.hpp"

#include <nlohmann/json.hpp>

#include "mbobs/json_reader.hpp"

namespace mbobs::filters {

extern const char* const kShippedTuningJson;  // generated from the shipped file (shipped_tuning.cpp.in)
extern const char* const kShippedTuningFile;

namespace {
// The NoiseParameters keys of one entry over `defaults`; nothing else is accepted.
NoiseParameters readEntry(const nlohmann::json& entry, const std::string& location, const NoiseParameters& defaults) {
  JsonReader reader(entry, location);
  const auto values = NoiseParameters::read(reader, defaults);
  reader.finish();
  return values;
}
}  // namespace

DemoTuning::DemoTuning(const nlohmann::json& table, const std::string& location) {
  if (!table.is_object()) throw InputError(location + ": expected an object of tuning keys, got " + table.dump());
  for (auto key = table.begin(); key != table.end(); ++key) {
    if (key.key() == "note") continue;
    const std::string at = location + ": /" + key.key();
    if (!key.value().is_object())
      throw InputError(at + ": expected an object {\"default\": {...}, \"<filter>\": {...}}, got " + key.value().dump());
    Entry entry;
    const auto& filters = key.value();
    entry.common = readEntry(filters.contains("default") ? filters.at("default") : nlohmann::json::object(),
                             at + "/default", NoiseParameters::classDefaults());
    for (auto filter = filters.begin(); filter != filters.end(); ++filter) {
      if (filter.key() == "note" || filter.key() == "default") continue;
      const std::string where = at + "/" + filter.key();
      nlohmann::json noise = filter.value();
      if (noise.is_object() && noise.contains("options")) {
        const auto& options = noise.at("options");
        if (!options.is_object())
          throw InputError(where + "/options: expected an object of the filter's own keys, got " + options.dump());
        entry.options[filter.key()] = Options{options, where + "/options"};
        noise.erase("options");
      }
      if (noise.is_object()) noise.erase("note");
      entry.filters[filter.key()] = readEntry(noise, where, entry.common);
    }
    entries_[key.key()] = std::move(entry);
  }
}

const DemoTuning& DemoTuning::shipped() {
  static const DemoTuning table(nlohmann::json::parse(kShippedTuningJson), kShippedTuningFile);
  return table;
}

NoiseParameters DemoTuning::defaultsFor(const std::string& filter, const std::string& key) const {
  const auto entry = entries_.find(key);
  if (entry == entries_.end()) return NoiseParameters::classDefaults();
  const auto own = entry->second.filters.find(filter);
  return own == entry->second.filters.end() ? entry->second.common : own->second;
}

DemoTuning::Options DemoTuning::optionsFor(const std::string& filter, const std::string& key) const {
  const auto entry = entries_.find(key);
  if (entry != entries_.end()) {
    const auto own = entry->second.options.find(filter);
    if (own != entry->second.options.end()) return own->second;
  }
  return Options{nlohmann::json::object(), "the tuning table (no options for " + filter + " on '" + key + "')"};
}

std::vector<std::string> DemoTuning::keys() const {
  std::vector<std::string> out;
  for (const auto& [key, entry] : entries_) out.push_back(key);
  return out;
}

}  // namespace mbobs::filters

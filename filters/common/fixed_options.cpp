#include "fixed_options.hpp"

#include "mbobs/error.hpp"

namespace mbobs::filters {

nlohmann::json withFixedOptions(const nlohmann::json& parameters, const nlohmann::json& fixed,
                                const std::string& location, const std::string& filter, const std::string& base) {
  nlohmann::json out = parameters.is_null() ? nlohmann::json::object() : parameters;
  if (!out.is_object()) return out;  // the filter's own reader refuses it with its message
  for (auto key = fixed.begin(); key != fixed.end(); ++key) {
    if (out.contains(key.key()) && out.at(key.key()) != key.value())
      throw InputError(location + "/" + key.key() + ": " + filter + " is " + base + " with \"" + key.key() +
                       "\": " + key.value().dump() + "; expected that or nothing, got " + out.at(key.key()).dump());
    out[key.key()] = key.value();
  }
  return out;
}

}  // namespace mbobs::filters

#pragma once
/// Toolbox estimators that are an existing filter with some options fixed (errorEKF_EJ is
/// errorEKF with "transition": "exact"): their parameters are the filter's, with those keys set.
#include <string>

#include <nlohmann/json.hpp>

namespace mbobs::filters {

/// `parameters` with every key of `fixed` set to its value. Throws InputError
/// "<location>/<key>: <filter> is <base> with "<key>": <value>; expected that or nothing, got <v>"
/// if `parameters` gives such a key another value.
nlohmann::json withFixedOptions(const nlohmann::json& parameters, const nlohmann::json& fixed,
                                const std::string& location, const std::string& filter, const std::string& base);

}  // namespace mbobs::filters

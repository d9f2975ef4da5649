#pragma once
/// An integer option that must be at least 1 (an iteration limit, a count of substeps): read, or
/// `fallback` if absent; throws InputError "<location>/<key>: expected an integer >= 1, got <v>".
#include <string>

#include "mbobs/error.hpp"
#include "mbobs/json_reader.hpp"

namespace mbobs::filters {

inline int positiveInteger(JsonReader& reader, const std::string& key, int fallback) {
  const int value = reader.integer(key, fallback);
  if (value < 1)
    throw InputError(reader.locationOf(key) + ": expected an integer >= 1, got " + std::to_string(value));
  return value;
}

}  // namespace mbobs::filters

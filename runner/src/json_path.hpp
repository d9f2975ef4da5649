#pragma once
// Locations in a JSON document for messages: "FILE: /sensor_sets/0/sensors/1/sigma: expected a
// non-negative number, got number -0.1" (JSON Pointer paths, RFC 6901). Private to the runner.
#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

namespace mbobs::runner {

/// "~" → "~0", "/" → "~1" (a key as one JSON Pointer component).
std::string escapePointer(const std::string& key);

/// The type and (shortened) text of a value: `number -0.1`, `string "abc"`, `an empty object`.
std::string describe(const nlohmann::json& value);

struct Where {
  std::string file;
  std::string path;  ///< JSON Pointer, "" for the document

  std::string text() const { return file + ": " + (path.empty() ? std::string("/") : path); }
  Where child(const std::string& key) const { return {file, path + "/" + escapePointer(key)}; }
  Where child(const char* key) const { return child(std::string(key)); }
  Where child(std::size_t index) const { return {file, path + "/" + std::to_string(index)}; }
  /// Throws InputError "FILE: PATH: what".
  [[noreturn]] void fail(const std::string& what) const;
};

/// Rejects the first key of `object` not in `allowed`, naming the nearest allowed key.
void checkKeys(const nlohmann::json& object, const Where& where,
               std::initializer_list<const char*> allowed);

}  // namespace mbobs::runner

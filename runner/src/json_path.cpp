#include "json_path.hpp"

#include <vector>

#include "mbobs/error.hpp"
#include "mbobs/json_reader.hpp"
#include "mbobs/json_text.hpp"

namespace mbobs::runner {

std::string escapePointer(const std::string& key) { return jsonPointerToken(key); }

std::string describe(const nlohmann::json& value) {
  if (value.is_object() && value.empty()) return "an empty object";
  if (value.is_array() && value.empty()) return "an empty array";
  if (value.is_null()) return "null";
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return std::string(value.type_name()) + " " + text;
}

void Where::fail(const std::string& what) const { throw InputError(text() + ": " + what); }

void checkKeys(const nlohmann::json& object, const Where& where,
               std::initializer_list<const char*> allowed) {
  const std::vector<std::string> names(allowed.begin(), allowed.end());
  for (const auto& item : object.items()) {
    bool known = false;
    for (const auto& name : names) known = known || name == item.key();
    if (known) continue;
    std::string list;
    for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
    const std::string nearest = JsonReader::nearest(item.key(), names);
    where.child(item.key())
        .fail("unknown key '" + item.key() + "'" +
              (nearest.empty() ? "" : "; did you mean '" + nearest + "'?") + " (expected one of: " +
              list + ")");
  }
}

}  // namespace mbobs::runner

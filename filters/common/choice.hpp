#pragma once
/// Options that take one of a few names ("correction": "first_order" | "projected" | ...): the
/// names and the values they stand for in one table, the check and the message in one place.
/// A filter reads the string with JsonReader::string, calls the reader's finish() (so an unknown
/// key is reported first), then chosen() turns the string into the value.
#include <initializer_list>
#include <string>
#include <utility>

#include "mbobs/json_reader.hpp"

namespace mbobs::filters {

template <class E>
using Names = std::initializer_list<std::pair<const char*, E>>;

/// The value named `given` at `key`; throws InputError "<location>/<key>: expected \"a\", \"b\"
/// or \"c\", got \"x\"" for any other name.
/// A key the reader has declared (JsonReader::declare) must declare these very names.
template <class E>
E chosen(const JsonReader& reader, const std::string& key, const std::string& given, Names<E> names) {
  std::string declared;
  for (const auto& [name, value] : names) {
    if (!declared.empty()) declared += '|';
    declared += name;
  }
  reader.checkChoices(key, declared);
  std::string expected;
  std::size_t k = 0;
  for (const auto& [name, value] : names) {
    if (given == name) return value;
    expected += std::string(k == 0 ? "" : k + 1 == names.size() ? " or " : ", ") + "\"" + name + "\"";
    ++k;
  }
  throw InputError(reader.locationOf(key) + ": expected " + expected + ", got \"" + given + "\"");
}

/// The name of `value` in `names` (for the resolved parameters).
template <class E>
std::string nameOf(E value, Names<E> names) {
  for (const auto& [name, candidate] : names)
    if (candidate == value) return name;
  return "";
}

}  // namespace mbobs::filters

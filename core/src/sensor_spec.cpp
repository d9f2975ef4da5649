#include "mbobs/sensor_spec.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <string_view>
#include <vector>

#include "mbobs/json_text.hpp"
#include "mbobs/text.hpp"

namespace mbobs {
namespace {

constexpr std::string_view kForm = "<plugin>:<attach>[:<key>=<value>,...]";

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

[[noreturn]] void malformed(const std::string& text, const std::string& why) {
  throw InputError("sensor spec '" + text + "': " + why + " (expected " + std::string(kForm) +
                   ", e.g. gyroscope:coupler:sigma=0.01)");
}

bool isWholeInteger(std::string_view s, long long& out) {
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  if (begin != end && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, out);
  return ec == std::errc() && ptr == end;
}

bool isWholeNumber(std::string_view s, double& out) {
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  if (begin != end && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, out, std::chars_format::general);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

nlohmann::json parseValue(const std::string& text, std::string_view key, std::string_view value) {
  if (value.empty()) malformed(text, "no value for '" + std::string(key) + "'");
  if (value.front() == '[') {
    try {
      return parseStrictJson(value, "");
    } catch (const InputError&) {
      malformed(text, "the value of '" + std::string(key) + "' is not a valid array");
    }
  }
  long long integer = 0;
  if (isWholeInteger(value, integer)) return integer;
  double number = 0.0;
  if (isWholeNumber(value, number)) return number;
  if (value == "true") return true;
  if (value == "false") return false;
  return std::string(value);
}

/// Splits at commas outside square brackets.
std::vector<std::string_view> splitItems(const std::string& text, std::string_view list) {
  std::vector<std::string_view> items;
  int depth = 0;
  std::size_t start = 0;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const char c = list[i];
    if (c == '[') ++depth;
    if (c == ']' && --depth < 0) malformed(text, "unbalanced ']'");
    if (c == ',' && depth == 0) {
      items.push_back(list.substr(start, i - start));
      start = i + 1;
    }
  }
  if (depth != 0) malformed(text, "unbalanced '['");
  items.push_back(list.substr(start));
  return items;
}

}  // namespace

SensorSpec parseSensorSpec(const std::string& text) {
  // Names and values go into JSON (messages, manifests), which holds only UTF-8 text.
  if (const auto bad = invalidUtf8At(text); bad != std::string_view::npos)
    throw InputError("sensor spec " + quoteBytes(text, 80) + ": expected UTF-8 text, got the byte " +
                     quoteBytes(text.substr(bad, 1), 1) + " at byte " + std::to_string(bad + 1) +
                     " (not valid UTF-8)");
  const std::string_view all(text);
  const auto colon1 = all.find(':');
  if (trim(all).empty()) malformed(text, "empty");
  if (colon1 == std::string_view::npos) malformed(text, "missing ':<attach>'");
  const std::string_view plugin = trim(all.substr(0, colon1));
  if (plugin.empty()) malformed(text, "empty plugin name");
  const auto colon2 = all.find(':', colon1 + 1);
  const std::string_view attach =
      trim(all.substr(colon1 + 1, colon2 == std::string_view::npos ? std::string_view::npos
                                                                   : colon2 - colon1 - 1));
  if (attach.empty()) malformed(text, "empty attachment (a body or coordinate name)");
  if (attach.find_first_of("=,[]") != std::string_view::npos)
    malformed(text, "the attachment '" + std::string(attach) + "' is not a name");

  SensorSpec spec;
  spec.plugin = std::string(plugin);
  spec.parameters = nlohmann::json::object();
  spec.parameters["attach"] = std::string(attach);
  if (colon2 == std::string_view::npos) return spec;

  const std::string_view list = all.substr(colon2 + 1);
  if (list.find(':') != std::string_view::npos)
    malformed(text, "':' inside the parameter list; separate parameters with ','");
  if (trim(list).empty()) malformed(text, "empty parameter list after the second ':'");
  for (const std::string_view rawItem : splitItems(text, list)) {
    const std::string_view item = trim(rawItem);
    if (item.empty()) malformed(text, "empty parameter (two ',' in a row or a trailing ',')");
    const auto eq = item.find('=');
    if (eq == std::string_view::npos)
      malformed(text, "parameter '" + std::string(item) + "' has no '=<value>'");
    const std::string key(trim(item.substr(0, eq)));
    if (key.empty()) malformed(text, "parameter '" + std::string(item) + "' has no key");
    for (const char c : key)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
        malformed(text, "parameter name '" + key + "' may hold only letters, digits and '_'");
    if (spec.parameters.contains(key))
      malformed(text, "parameter '" + key + "' given twice" +
                          (key == "attach" ? " (the attachment is the part after the first ':')"
                                           : ""));
    spec.parameters[key] = parseValue(text, key, trim(item.substr(eq + 1)));
  }
  return spec;
}

}  // namespace mbobs

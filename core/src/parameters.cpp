#include "mbobs/parameters.hpp"

#include <nlohmann/json.hpp>

namespace mbobs {

std::vector<std::string> choicesOf(const ParameterDeclaration& p) {
  std::vector<std::string> out;
  if (p.type != ParameterType::choice) return out;
  const std::string range = p.range;
  std::size_t start = 0;
  while (start <= range.size()) {
    const std::size_t end = std::min(range.find('|', start), range.size());
    out.push_back(range.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

std::string describeRange(const ParameterDeclaration& p) {
  const std::string extra = p.range[0] != '\0' ? std::string(" ") + p.range : std::string();
  switch (p.type) {
    case ParameterType::number: return "a finite number" + extra;
    case ParameterType::positive: return "a number > 0" + extra;
    case ParameterType::nonNegative: return "a number ≥ 0" + extra;
    case ParameterType::integer: return "an integer" + extra;
    case ParameterType::boolean: return "true or false";
    case ParameterType::string: return "a string" + extra;
    case ParameterType::choice: {
      std::string text = "one of";
      for (const auto& c : choicesOf(p)) text += " \"" + c + "\"";
      return text;
    }
    case ParameterType::numbers: return "an array of numbers" + extra;
    case ParameterType::names: return "an array of names" + extra;
    case ParameterType::perDof: return "a number ≥ 0, or {\"<DOF>\": number ≥ 0, \"default\": number ≥ 0}";
    case ParameterType::object: return "an object" + extra;
    case ParameterType::any: return p.range[0] != '\0' ? std::string(p.range) : "any JSON value";
  }
  return "";
}

namespace {

nlohmann::json typeSchema(const ParameterDeclaration& p) {
  using nlohmann::json;
  const json nonNegative = {{"type", "number"}, {"minimum", 0}};
  switch (p.type) {
    case ParameterType::number: return {{"type", "number"}};
    case ParameterType::positive: return {{"type", "number"}, {"exclusiveMinimum", 0}};
    case ParameterType::nonNegative: return nonNegative;
    case ParameterType::integer: return {{"type", "integer"}};
    case ParameterType::boolean: return {{"type", "boolean"}};
    case ParameterType::string: return {{"type", "string"}};
    case ParameterType::choice: return {{"enum", choicesOf(p)}};
    case ParameterType::numbers: return {{"type", "array"}, {"items", {{"type", "number"}}}};
    case ParameterType::names: return {{"type", "array"}, {"items", {{"type", "string"}}}};
    case ParameterType::perDof:
      return {{"anyOf", json::array({nonNegative, {{"type", "object"}, {"additionalProperties", nonNegative}}})}};
    case ParameterType::object: return {{"type", "object"}};
    case ParameterType::any: return json::object();
  }
  return json::object();
}

}  // namespace

nlohmann::json parametersSchema(ParameterList parameters) {
  using nlohmann::json;
  json properties = json::object();
  for (const auto& p : parameters) {
    json property = typeSchema(p);
    std::string description = p.meaning;
    if (p.unit[0] != '\0') description += " [" + std::string(p.unit) + "]";
    property["description"] = description + " (" + describeRange(p) + ")";
    if (p.fallback[0] != '\0') {
      const json fallback = json::parse(p.fallback, nullptr, false);
      if (!fallback.is_discarded()) property["default"] = fallback;
    }
    properties[p.key] = property;
  }
  return {{"type", "object"}, {"properties", properties}, {"additionalProperties", false}};
}

}  // namespace mbobs

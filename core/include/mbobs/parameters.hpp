#pragma once
/// A plugin's parameters, declared once: the table a plugin hands to JsonReader::declare when it
/// reads them (the reader then refuses an undeclared read and a read of another type, range or
/// default than declared, so the table cannot drift from the code), that the PluginDescriptor
/// points to, and from which `mbobs plugins --describe` and `mbobs schema` are written.
///
///   constexpr ParameterDeclaration kParameters[] = {
///       {"sigma", ParameterType::nonNegative, "rad/s", "0.01", "", "standard deviation of the noise"},
///       {"update", ParameterType::choice, "", "\"batch\"", "batch|sequential", "how readings are applied"}};
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "mbobs/error.hpp"

namespace mbobs {

enum class ParameterType : int {
  number = 1,   ///< any finite number (JsonReader::number)
  positive,     ///< a number > 0 (positiveNumber)
  nonNegative,  ///< a number ≥ 0 (nonNegativeNumber)
  integer,      ///< integer; `range` may hold "≥ 1" or "a to b" (checked by the plugin)
  boolean,
  string,       ///< free text, a name or a file
  choice,       ///< one of the names in `range`, separated by '|'
  numbers,      ///< an array of numbers (`range` may give its size or order)
  names,        ///< an array of strings (DOF, body or column names)
  perDof,       ///< a number ≥ 0, or {"<DOF>": number ≥ 0, ..., "default": number ≥ 0}
  object,       ///< a nested object (its keys described in `meaning` or the docs)
  any,          ///< a value of several forms (`range` says which), read by several calls: unchecked
};

struct ParameterDeclaration {
  const char* key;
  ParameterType type;
  const char* unit;      ///< SI unit ("rad/s", "m", "1" for a ratio), "" where none applies
  const char* fallback;  ///< the default as JSON text; "" for a required key or one with no default
  const char* range;     ///< choices "a|b|c", or a few words beyond the type ("≥ 1", "[front, rear]")
  const char* meaning;   ///< one sentence
};

/// The declarations of one plugin (a view of a static table; empty if it declares none).
struct ParameterList {
  const ParameterDeclaration* items = nullptr;
  int count = 0;
  template <int N>
  constexpr ParameterList(const ParameterDeclaration (&table)[N]) : items(table), count(N) {}  // NOLINT
  template <std::size_t N>
  constexpr ParameterList(const std::array<ParameterDeclaration, N>& table)  // NOLINT
      : items(table.data()), count(static_cast<int>(N)) {}
  constexpr ParameterList() = default;
  const ParameterDeclaration* begin() const { return items; }
  const ParameterDeclaration* end() const { return items + count; }
  const ParameterDeclaration* find(const std::string& key) const {
    for (const auto& p : *this)
      if (key == p.key) return &p;
    return nullptr;
  }
};

/// Two tables as one (rows shared by several plugins, then a plugin's own), at compile time.
template <std::size_t N, std::size_t M>
constexpr std::array<ParameterDeclaration, N + M> joined(const std::array<ParameterDeclaration, N>& a,
                                                         const std::array<ParameterDeclaration, M>& b) {
  std::array<ParameterDeclaration, N + M> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = a[i];
  for (std::size_t i = 0; i < M; ++i) out[N + i] = b[i];
  return out;
}

/// A table with one key's declared default (JSON text) and meaning replaced: a plugin that is
/// another's with a different default (CEKF_TR's tolerance, errorEKF_EJ's transition).
template <std::size_t N>
constexpr std::array<ParameterDeclaration, N> withDefault(std::array<ParameterDeclaration, N> table, const char* key,
                                                          const char* fallback, const char* meaning) {
  for (auto& p : table)
    if (std::string_view(p.key) == key) {
      p.fallback = fallback;
      p.meaning = meaning;
    }
  return table;
}

/// "a number > 0", "one of \"batch\", \"sequential\"", ... (the allowed range, for people).
MBOBS_VISIBLE std::string describeRange(const ParameterDeclaration& p);
/// The choices of a ParameterType::choice declaration.
MBOBS_VISIBLE std::vector<std::string> choicesOf(const ParameterDeclaration& p);
/// The JSON Schema (draft-07) of the plugin's parameters object: every declared key with its
/// type, range, default and description, no other key.
MBOBS_VISIBLE nlohmann::json parametersSchema(ParameterList parameters);

}  // namespace mbobs

#pragma once
/// Strict reading of a JSON object of parameters: every key read is checked for type and
/// range, and finish() rejects the keys nobody read, suggesting the nearest valid key.
/// Messages start with the location given at construction (file and JSON path), e.g.
///   "configs/a.json: /filters/0/parameters/initial_variance: expected a positive number, got -1"
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "mbobs/error.hpp"
#include "mbobs/parameters.hpp"

namespace mbobs {

class MBOBS_VISIBLE JsonReader {
public:
  /// Throws InputError unless `object` is a JSON object (null counts as an empty object).
  JsonReader(const nlohmann::json& object, std::string location);
  ~JsonReader();

  /// From now on reads against a plugin's declarations (parameters.hpp): reading a key that is
  /// not declared, or as another type or with another default than declared, is a bug of the
  /// plugin and throws std::logic_error; finish() names the declared keys.
  void declare(ParameterList parameters);

  /// In declared mode, that `key` is declared as a choice of exactly `choices` ("a|b|c");
  /// std::logic_error otherwise.
  void checkChoices(const std::string& key, const std::string& choices) const;

  bool has(const std::string& key) const;
  double number(const std::string& key, double fallback);
  double positiveNumber(const std::string& key, double fallback);
  double nonNegativeNumber(const std::string& key, double fallback);
  int integer(const std::string& key, int fallback);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key, const std::string& fallback);
  /// An array of numbers; expectedSize 0 accepts any length.
  std::vector<double> numbers(const std::string& key, const std::vector<double>& fallback,
                              std::size_t expectedSize = 0);
  /// The raw value of a key (marks it read); throws InputError if absent.
  const nlohmann::json& value(const std::string& key);
  /// "location/key", for nested readers.
  std::string locationOf(const std::string& key) const;
  /// Throws InputError for the first key that was never read, naming the nearest valid key and
  /// every valid key.
  void finish() const;

  /// The candidate closest to `word` by edit distance, or "" if none is reasonably close.
  static std::string nearest(const std::string& word, const std::vector<std::string>& candidates);

private:
  /// In declared mode: that `key` is declared with one of `types` and, where the declaration
  /// gives a default, that `fallback` is it.
  void check(const std::string& key, std::initializer_list<ParameterType> types, const nlohmann::json& fallback) const;
  double finiteNumber(const std::string& key, double fallback);

  const nlohmann::json& object_;
  std::string location_;
  std::set<std::string> read_;
  mutable std::set<std::string> known_;  ///< every key asked for, present or not
  ParameterList declared_;
  bool declaredMode_ = false;
};

}  // namespace mbobs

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

namespace mbobs {

class MBOBS_VISIBLE JsonReader {
public:
  /// Throws InputError unless `object` is a JSON object (null counts as an empty object).
  JsonReader(const nlohmann::json& object, std::string location);
  ~JsonReader();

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
  /// Throws InputError for the first key that was never read.
  void finish() const;

  /// The candidate closest to `word` by edit distance, or "" if none is reasonably close.
  static std::string nearest(const std::string& word, const std::vector<std::string>& candidates);

private:
  const nlohmann::json& object_;
  std::string location_;
  std::set<std::string> read_;
  mutable std::set<std::string> known_;  ///< every key asked for, present or not
};

}  // namespace mbobs

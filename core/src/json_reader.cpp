#include "mbobs/json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace mbobs {
namespace {
const nlohmann::json& emptyObject() {
  static const nlohmann::json empty = nlohmann::json::object();
  return empty;
}
std::string describe(const nlohmann::json& v) {
  std::string text = v.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return std::string(v.type_name()) + " " + text;
}
}  // namespace

JsonReader::JsonReader(const nlohmann::json& object, std::string location)
    : object_(object.is_null() ? emptyObject() : object), location_(std::move(location)) {
  if (!object_.is_object())
    throw InputError(location_ + ": expected an object, got " + describe(object_));
}

JsonReader::~JsonReader() = default;

void JsonReader::declare(ParameterList parameters) {
  declared_ = parameters;
  declaredMode_ = true;
}

namespace {
bool sameDefault(const nlohmann::json& declared, const nlohmann::json& fallback) {
  if (declared.is_number() && fallback.is_number()) {
    const double a = declared.get<double>(), b = fallback.get<double>();
    return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b));
  }
  if (declared.is_array() && fallback.is_array() && declared.size() == fallback.size()) {
    for (std::size_t i = 0; i < declared.size(); ++i)
      if (!sameDefault(declared[i], fallback[i])) return false;
    return true;
  }
  return declared == fallback;
}
}  // namespace

void JsonReader::check(const std::string& key, std::initializer_list<ParameterType> types,
                       const nlohmann::json& fallback) const {
  if (!declaredMode_) return;
  const ParameterDeclaration* d = declared_.find(key);
  const std::string where = "parameter '" + key + "' at " + location_;
  if (d == nullptr) throw std::logic_error(where + " is read but not declared by its plugin");
  if (d->type == ParameterType::any) return;  // several forms, each read its own way: its range says which
  if (types.size() > 0 && std::find(types.begin(), types.end(), d->type) == types.end())
    throw std::logic_error(where + " is read as another type than its declaration says (" + describeRange(*d) + ")");
  if (fallback.is_null() || d->fallback[0] == '\0') return;
  const auto declared = nlohmann::json::parse(d->fallback, nullptr, false);
  if (declared.is_discarded()) throw std::logic_error(where + ": its declared default is not JSON: " + d->fallback);
  if (!sameDefault(declared, fallback))
    throw std::logic_error(where + " has the default " + fallback.dump() + " in the code but " + d->fallback +
                           " in its declaration");
}

void JsonReader::checkChoices(const std::string& key, const std::string& choices) const {
  check(key, {ParameterType::choice}, nullptr);
  if (declaredMode_ && choices != declared_.find(key)->range)
    throw std::logic_error("parameter '" + key + "' at " + location_ + " takes " + choices + " in the code but " +
                           declared_.find(key)->range + " in its declaration");
}

bool JsonReader::has(const std::string& key) const {
  check(key, {}, nullptr);
  known_.insert(key);
  return object_.contains(key);
}

std::string JsonReader::locationOf(const std::string& key) const { return location_ + "/" + key; }

const nlohmann::json& JsonReader::value(const std::string& key) {
  if (!has(key)) throw InputError(locationOf(key) + ": missing required key");
  read_.insert(key);
  return object_.at(key);
}

double JsonReader::number(const std::string& key, double fallback) {
  check(key, {ParameterType::number}, fallback);
  return finiteNumber(key, fallback);
}

double JsonReader::finiteNumber(const std::string& key, double fallback) {
  if (!has(key)) return fallback;
  const auto& v = value(key);
  if (!v.is_number()) throw InputError(locationOf(key) + ": expected a number, got " + describe(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw InputError(locationOf(key) + ": expected a finite number");
  return x;
}

double JsonReader::positiveNumber(const std::string& key, double fallback) {
  check(key, {ParameterType::positive}, fallback);
  const double x = finiteNumber(key, fallback);
  if (!(x > 0.0))
    throw InputError(locationOf(key) + ": expected a positive number, got " + std::to_string(x));
  return x;
}

double JsonReader::nonNegativeNumber(const std::string& key, double fallback) {
  check(key, {ParameterType::nonNegative, ParameterType::perDof}, fallback);
  const double x = finiteNumber(key, fallback);
  if (!(x >= 0.0))
    throw InputError(locationOf(key) + ": expected a non-negative number, got " +
                     std::to_string(x));
  return x;
}

int JsonReader::integer(const std::string& key, int fallback) {
  check(key, {ParameterType::integer}, fallback);
  if (!has(key)) return fallback;
  const auto& v = value(key);
  if (!v.is_number_integer())
    throw InputError(locationOf(key) + ": expected an integer, got " + describe(v));
  return v.get<int>();
}

bool JsonReader::boolean(const std::string& key, bool fallback) {
  check(key, {ParameterType::boolean}, fallback);
  if (!has(key)) return fallback;
  const auto& v = value(key);
  if (!v.is_boolean()) throw InputError(locationOf(key) + ": expected true or false, got " + describe(v));
  return v.get<bool>();
}

std::string JsonReader::string(const std::string& key, const std::string& fallback) {
  check(key, {ParameterType::string, ParameterType::choice}, fallback);
  if (!has(key)) return fallback;
  const auto& v = value(key);
  if (!v.is_string()) throw InputError(locationOf(key) + ": expected a string, got " + describe(v));
  return v.get<std::string>();
}

std::vector<double> JsonReader::numbers(const std::string& key, const std::vector<double>& fallback,
                                        std::size_t expectedSize) {
  check(key, {ParameterType::numbers, ParameterType::any}, fallback);
  if (!has(key)) return fallback;
  const auto& v = value(key);
  if (!v.is_array()) throw InputError(locationOf(key) + ": expected an array of numbers, got " + describe(v));
  if (expectedSize != 0 && v.size() != expectedSize)
    throw InputError(locationOf(key) + ": expected " + std::to_string(expectedSize) +
                     " numbers, got " + std::to_string(v.size()));
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
      throw InputError(locationOf(key) + "/" + std::to_string(i) + ": expected a finite number, got " +
                       describe(v[i]));
    out.push_back(v[i].get<double>());
  }
  return out;
}

void JsonReader::finish() const {
  std::vector<std::string> known;
  if (declaredMode_)
    for (const auto& p : declared_) known.emplace_back(p.key);
  else
    known.assign(known_.begin(), known_.end());
  std::sort(known.begin(), known.end());
  for (const auto& item : object_.items()) {
    if (read_.count(item.key())) continue;
    std::string message = location_ + ": unknown key '" + item.key() + "'";
    const std::string suggestion = nearest(item.key(), known);
    if (!suggestion.empty()) message += "; did you mean '" + suggestion + "'?";
    if (!known.empty()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      message += " (valid keys: " + list + ")";
    }
    throw InputError(message);
  }
}

std::string JsonReader::nearest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t bestDistance = std::max<std::size_t>(3, word.size() / 3) + 1;
  for (const auto& candidate : candidates) {
    std::vector<std::size_t> row(candidate.size() + 1);
    for (std::size_t j = 0; j <= candidate.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= word.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= candidate.size(); ++j) {
        const std::size_t above = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1,
                           diagonal + (word[i - 1] == candidate[j - 1] ? 0u : 1u)});
        diagonal = above;
      }
    }
    if (row[candidate.size()] < bestDistance) {
      bestDistance = row[candidate.size()];
      best = candidate;
    }
  }
  return best;
}

}  // namespace mbobs

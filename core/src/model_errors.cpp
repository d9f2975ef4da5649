#include "mbobs/model_errors.hpp"

#include <algorithm>
#include <array>
#include <utility>

namespace mbobs {
namespace {
constexpr std::array<std::pair<ModelErrors::Kind, const char*>, 8> kNames{{
    {ModelErrors::Kind::gravity, "gravity"},
    {ModelErrors::Kind::initialPosition, "initial_position"},
    {ModelErrors::Kind::initialVelocity, "initial_velocity"},
    {ModelErrors::Kind::dampingRemoved, "damping_removed"},
    {ModelErrors::Kind::dampingAdded, "damping_added"},
    {ModelErrors::Kind::barLength, "bar_length"},
    {ModelErrors::Kind::mass, "mass"},
    {ModelErrors::Kind::constantTorque, "constant_torque"},
}};
}  // namespace

bool ModelErrors::has(Kind kind) const {
  return std::find(kinds.begin(), kinds.end(), kind) != kinds.end();
}

std::string ModelErrors::name(Kind kind) {
  for (const auto& [k, n] : kNames)
    if (k == kind) return n;
  return "unknown";
}

ModelErrors::Kind ModelErrors::parse(const std::string& text) {
  for (const auto& [k, n] : kNames)
    if (text == n) return k;
  std::string list;
  for (const auto& entry : kNames) list += (list.empty() ? "" : ", ") + std::string(entry.second);
  throw InputError("unknown model error '" + text + "'; expected one of: " + list);
}

std::vector<std::string> ModelErrors::names() {
  std::vector<std::string> out;
  for (const auto& entry : kNames) out.emplace_back(entry.second);
  return out;
}

}  // namespace mbobs

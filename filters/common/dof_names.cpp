#include "dof_names.hpp"

#include <algorithm>
#include <vector>

#include <nlohmann/json.hpp>

#include "mbobs/error.hpp"
#include "mbobs/json_reader.hpp"

namespace mbobs::filters {

int dofPosition(const Model& model, const std::string& name, const std::string& location,
                const std::string& alsoAccepted) {
  const auto names = model.coordinateNames();
  const auto& independent = model.independentIndices();
  std::vector<std::string> dofs;
  for (const int c : independent) dofs.push_back(names[static_cast<std::size_t>(c)]);
  const auto it = std::find(dofs.begin(), dofs.end(), name);
  if (it != dofs.end()) return static_cast<int>(it - dofs.begin());
  std::string list;
  for (const auto& dof : dofs) list += (list.empty() ? "" : ", ") + dof;
  const std::string tail = "; its DOFs: " + list + (alsoAccepted.empty() ? "" : " (or " + alsoAccepted + ")");
  if (std::find(names.begin(), names.end(), name) != names.end())
    throw InputError(location + ": '" + name + "' is not an independent coordinate (DOF) of model '" + model.name() +
                     "'" + tail);
  const std::string nearest = JsonReader::nearest(name, dofs);
  throw InputError(location + ": '" + name + "' is not a DOF of model '" + model.name() + "'" +
                   (nearest.empty() ? "" : " (did you mean '" + nearest + "'?)") + tail);
}

namespace {
/// What was found, as the other messages show it: "number 1", "string \"x\"".
std::string describe(const nlohmann::json& value) { return std::string(value.type_name()) + " " + value.dump(); }
}  // namespace

std::vector<std::string> dofNameList(JsonReader& reader, const std::string& key) {
  std::vector<std::string> names;
  if (!reader.has(key)) return names;
  const auto& list = reader.value(key);
  if (!list.is_array())
    throw InputError(reader.locationOf(key) + ": expected an array of coordinate names, got " + describe(list));
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!list[i].is_string())
      throw InputError(reader.locationOf(key) + "/" + std::to_string(i) +
                       ": expected a coordinate name (string), got " + describe(list[i]));
    names.push_back(list[i].get<std::string>());
  }
  return names;
}

std::vector<int> estimatedDofs(const std::string& location, const Model& model,
                               const std::vector<std::string>& excluded) {
  const int f = model.dofCount();
  std::vector<bool> keep(static_cast<std::size_t>(f), true);
  for (std::size_t i = 0; i < excluded.size(); ++i)
    keep[static_cast<std::size_t>(dofPosition(model, excluded[i], location + "/" + std::to_string(i)))] =
        false;
  std::vector<int> estimated;
  for (int j = 0; j < f; ++j)
    if (keep[static_cast<std::size_t>(j)]) estimated.push_back(j);
  if (estimated.empty()) throw InputError(location + ": every DOF is excluded");
  return estimated;
}

}  // namespace mbobs::filters

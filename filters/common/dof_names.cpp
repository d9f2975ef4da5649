#include "dof_names.hpp"

#include <algorithm>
#include <vector>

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

}  // namespace mbobs::filters

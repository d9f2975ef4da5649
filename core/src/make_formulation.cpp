#include "mbobs/dynamics.hpp"

namespace mbobs {

std::vector<std::string> formulationNames() {
  return {"ali3p", "matrixr", "matrixr-euler", "lagrange-baumgarte"};
}

std::unique_ptr<TimeStepper> makeFormulation(const Model& model, const std::string& name) {
  if (name == "ali3p") return makeAli3p(model);
  if (name == "matrixr") return makeTrapezoidal(makeMatrixR(model));
  if (name == "matrixr-euler") return makeForwardEuler(makeMatrixR(model));
  if (name == "lagrange-baumgarte") return makeTrapezoidal(makeLagrangeBaumgarte(model));
  std::string list;
  for (const auto& known : formulationNames()) list += (list.empty() ? "" : ", ") + known;
  throw InputError("unknown formulation '" + name + "'; expected one of: " + list);
}

}  // namespace mbobs

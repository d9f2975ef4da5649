#include "mbobs/dynamics.hpp"

namespace mbobs {

std::vector<std::string> formulationNames() {
  return {"ali3p", "ali3p-dense", "ali3p-sparse", "matrixr", "matrixr-euler", "lagrange-baumgarte"};
}

std::unique_ptr<TimeStepper> makeFormulation(const Model& model, const std::string& name) {
  if (name == "ali3p") return makeAli3p(model);
  if (name == "ali3p-dense" || name == "ali3p-sparse") {
    Ali3pOptions options;
    options.linearSolver = name == "ali3p-dense" ? LinearSolverChoice::dense : LinearSolverChoice::sparse;
    return makeAli3p(model, options);
  }
  if (name == "matrixr") return makeTrapezoidal(makeMatrixR(model));
  if (name == "matrixr-euler") return makeForwardEuler(makeMatrixR(model));
  if (name == "lagrange-baumgarte") return makeTrapezoidal(makeLagrangeBaumgarte(model));
  std::string list;
  for (const auto& known : formulationNames()) list += (list.empty() ? "" : ", ") + known;
  throw InputError("unknown formulation '" + name + "'; expected one of: " + list);
}

}  // namespace mbobs

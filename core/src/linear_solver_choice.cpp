#include "mbobs/linear_solver.hpp"

namespace mbobs {

bool usesSparsePath(const Model& model, LinearSolverChoice choice) {
  switch (choice) {
    case LinearSolverChoice::dense: return false;
    case LinearSolverChoice::sparse: return true;
    case LinearSolverChoice::automatic:
      return model.hasSparseStructure() && model.coordinateCount() >= kSparseCoordinateThreshold;
  }
  return false;
}

LinearSolverChoice parseLinearSolverChoice(const std::string& name) {
  if (name == "dense") return LinearSolverChoice::dense;
  if (name == "sparse") return LinearSolverChoice::sparse;
  if (name == "auto") return LinearSolverChoice::automatic;
  throw InputError("unknown linear solver '" + name + "'; expected one of: dense, sparse, auto");
}

std::string linearSolverChoiceName(LinearSolverChoice choice) {
  switch (choice) {
    case LinearSolverChoice::dense: return "dense";
    case LinearSolverChoice::sparse: return "sparse";
    case LinearSolverChoice::automatic: return "auto";
  }
  return "auto";
}

}  // namespace mbobs

#pragma once
/// errorEKF's options (error_ekf.hpp documents each key): a struct with the defaults, read
/// strictly from the filter's JSON parameters, validated and resolved against the model (DOF
/// names to positions) in read(), and written back by resolved() for the manifest.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "heading_velocity.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/linear_solver.hpp"
#include "mbobs/model.hpp"
#include "noise_parameters.hpp"

namespace mbobs::filters {

struct ErrorEkfOptions {
  enum class Formulation { ali3p, matrixr };
  enum class Correction { firstOrder, projected, positionProblem };
  enum class Linearisation { kinematic, dynamic };  // "acceleration_jacobian"
  enum class Transition { kinematic, dynamic, exact };

  NoiseParameters noise;
  Formulation formulation = Formulation::ali3p;
  double penalty = Ali3pOptions{}.penalty;  ///< ALI3-P's α; only with the ali3p formulation
  Correction correction = Correction::firstOrder;
  LinearSolverChoice linearSolver = LinearSolverChoice::automatic;
  Ali3pOptions::SparseTangent sparseTangent = Ali3pOptions::SparseTangent::automatic;
  bool sequentialUpdate = false;            ///< "update": "sequential" (else "batch")
  bool startFromGivenAcceleration = false;  ///< "start_acceleration": "given" (else "zero")
  Linearisation accelerationJacobian = Linearisation::kinematic;
  Transition transition = Transition::kinematic;
  int sensitivityRefresh = 1;    ///< "sensitivity_refresh_steps" (≥ 1)
  int linearisationRefresh = 1;  ///< "linearisation_refresh_steps" (≥ 1; > 1 with position_problem only)
  // DOF names as given (written back so) and what they resolve to on the model.
  std::vector<std::string> excludedNames, quasiStaticNames, kinematicNames;
  std::vector<int> estimated;           ///< positions in independentIndices() of the estimated DOFs
  std::vector<int> excluded;            ///< the others
  std::vector<int> quasiStaticColumns;  ///< positions in `estimated` of the quasi_static_dofs
  std::vector<int> kinematicOnly;       ///< positions of acceleration_kinematic_dofs
  HeadingVelocity heading;              ///< "heading_velocity" (inactive if absent)

  /// Reads, checks and resolves `parameters` on `model`, the noise keys over `noiseDefaults`.
  /// Throws InputError naming `location` and the key.
  static ErrorEkfOptions read(const nlohmann::json& parameters, const std::string& location, const Model& model,
                              const NoiseParameters& noiseDefaults);
  /// Every key with the value in force.
  nlohmann::json resolved() const;
};

}  // namespace mbobs::filters

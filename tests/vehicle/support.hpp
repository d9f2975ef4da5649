#pragma once
// Shared helpers of the vehicle tests: models with a test maneuver, random consistent states,
// central finite differences.
#include <functional>
#include <random>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "mbobs/state.hpp"
#include "support/finite_difference.hpp"
#include "vehicle_model.hpp"

namespace vt {

/// Writes `text` to a fresh file in a per-process temporary folder; returns its path.
std::string writeTemporary(const std::string& name, const std::string& text);

/// A maneuver with every input active and changing: steering ramps through ±0.1 rad, drive torque
/// and brake pressure overlap (t = 0 … 4 s). Its path.
std::string testManeuver();

/// VehicleParameters::fromJson of `overrides` (defaults otherwise).
mbobs::vehicle::VehicleModel makeModel(const nlohmann::json& overrides = nlohmann::json::object());

/// q with the independent coordinates z and every other coordinate placed by the constraints at
/// time t (steering from the model), then polished by the position problem.
Eigen::VectorXd poseFromIndependent(const mbobs::vehicle::VehicleModel& model, const Eigen::VectorXd& z, double t);

/// A random consistent state near the static pose (tyres in contact when `grounded`), at time t:
/// heading anywhere, speeds 3–10 m/s, small pitch/roll/travel, random rates.
mbobs::State randomState(const mbobs::vehicle::VehicleModel& model, std::mt19937& rng, double t,
                         bool grounded = true);

using mbobs_test::jacobianFD;  ///< central differences (tests/support/finite_difference.hpp)

/// max |a − b| / (1 + max |b|).
double relativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

}  // namespace vt

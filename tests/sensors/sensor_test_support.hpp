#pragma once
// Helpers of the sensor tests: random consistent states of a model, sensor construction and
// central finite differences of a sensor's measurement function.
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "mbobs/kinematics.hpp"
#include "mbobs/model.hpp"
#include "mbobs/sensor.hpp"

namespace sensor_test {

struct State {
  Eigen::VectorXd q, qp, qpp;
};

/// A consistent state: random DOFs in (−π, π], position problem from the model's guess, random
/// DOF velocities in ±3 rad/s and accelerations in ±10 rad/s².
State randomState(const mbobs::Model& model, std::mt19937& rng);
/// The consistent state at the given DOF values, velocities and accelerations; `guess` (if not
/// empty) starts the position problem.
State stateAt(const mbobs::Model& model, const Eigen::VectorXd& z, const Eigen::VectorXd& zp,
              const Eigen::VectorXd& zpp, const Eigen::VectorXd& guess = {});

double measure(const mbobs::Sensor& sensor, const State& s);

struct Jacobians {
  Eigen::RowVectorXd hq, hqp, hqpp;
};
Jacobians analytic(const mbobs::Sensor& sensor, const State& s);
/// Central differences with step `step`, each entry of q, q̇, q̈ perturbed alone. If `angular`,
/// differences are wrapped to (−π, π] (for the angle sensor near ±π).
Jacobians finiteDifferences(const mbobs::Sensor& sensor, const State& s, bool angular,
                            double step = 1e-6);

/// Every model the tests run on: the four-bar and, when built, the five-bar.
std::vector<std::shared_ptr<const mbobs::Model>> models();

/// A sensor built by the class T from JSON parameters.
template <class T>
std::unique_ptr<mbobs::Sensor> make(const mbobs::Model& model, const nlohmann::json& parameters) {
  return std::make_unique<T>(model, parameters);
}

}  // namespace sensor_test

#include "error_ekf.hpp"

#include <algorithm>
#include <chrono>

#include <nlohmann/json.hpp>

#include "mbobs/index_ops.hpp"
#include "mbobs/json_reader.hpp"

namespace mbobs::filters {
namespace {

/// What was found, as the other messages show it: "number 1", "string \"x\"".
std::string describe(const nlohmann::json& value) { return std::string(value.type_name()) + " " + value.dump(); }

}  // namespace

void ErrorEkf::initialize(const FilterSetup& setup) {
  model_ = setup.model;
  sensors_ = setup.sensors;
  dt_ = setup.dt;
  JsonReader reader(setup.parameters, "filter 'errorEKF' parameters");
  const auto noise = NoiseParameters::read(reader, NoiseParameters::defaultsFor("errorEKF", model_->name()));
  const std::string formulation = reader.string("formulation", "ali3p");
  const std::string correction = reader.string("correction", "first_order");
  const std::string linearSolverName = reader.string("linear_solver", "auto");
  const std::string updateMode = reader.string("update", "batch");
  const std::string startAcceleration = reader.string("start_acceleration", "zero");
  std::vector<std::string> excluded;
  if (reader.has("excluded_dofs")) {
    const auto& list = reader.value("excluded_dofs");
    if (!list.is_array())
      throw InputError(reader.locationOf("excluded_dofs") + ": expected an array of coordinate names, got " +
                       describe(list));
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (!list[i].is_string())
        throw InputError(reader.locationOf("excluded_dofs") + "/" + std::to_string(i) +
                         ": expected a coordinate name (string), got " + describe(list[i]));
      excluded.push_back(list[i].get<std::string>());
    }
  }
  reader.finish();
  if (startAcceleration != "zero" && startAcceleration != "given")
    throw InputError(reader.locationOf("start_acceleration") + ": expected \"zero\" or \"given\", got \"" +
                     startAcceleration + "\"");
  if (updateMode != "batch" && updateMode != "sequential")
    throw InputError(reader.locationOf("update") + ": expected \"batch\" or \"sequential\", got \"" +
                     updateMode + "\"");
  LinearSolverChoice linearSolver = LinearSolverChoice::automatic;
  try {
    linearSolver = parseLinearSolverChoice(linearSolverName);
  } catch (const InputError& e) {
    throw InputError(reader.locationOf("linear_solver") + ": " + e.what());
  }
  if (formulation != "ali3p" && formulation != "matrixr")
    throw InputError(reader.locationOf("formulation") + ": expected \"ali3p\" or \"matrixr\", got \"" +
                     formulation + "\"");
  if (correction != "first_order" && correction != "position_problem")
    throw InputError(reader.locationOf("correction") +
                     ": expected \"first_order\" or \"position_problem\", got \"" + correction + "\"");
  positionProblemCorrection_ = correction == "position_problem";
  resolved_ = nlohmann::json::object();
  noise.writeTo(resolved_);
  resolved_["formulation"] = formulation;
  resolved_["correction"] = correction;
  resolved_["linear_solver"] = linearSolverName;
  resolved_["update"] = updateMode;
  resolved_["start_acceleration"] = startAcceleration;
  resolved_["excluded_dofs"] = excluded;

  const int n = model_->coordinateCount();
  const int f = model_->dofCount();
  const int p = sensors_->dimension();
  // The DOFs whose errors are estimated: all but the excluded ones (a DOF no sensor observes
  // makes its error variance grow without bound; it then just follows the dynamics).
  const auto& independent = model_->independentIndices();
  std::vector<bool> keep(static_cast<std::size_t>(f), true);
  for (std::size_t i = 0; i < excluded.size(); ++i) {
    int coordinate = -1;
    try {
      coordinate = model_->coordinateIndex(excluded[i]);
    } catch (const InputError& e) {
      throw InputError(reader.locationOf("excluded_dofs") + "/" + std::to_string(i) + ": " + e.what());
    }
    const auto it = std::find(independent.begin(), independent.end(), coordinate);
    if (it == independent.end())
      throw InputError(reader.locationOf("excluded_dofs") + "/" + std::to_string(i) + ": '" + excluded[i] +
                       "' is not an independent coordinate (DOF) of model '" + model_->name() + "'");
    keep[static_cast<std::size_t>(it - independent.begin())] = false;
  }
  estimated_.clear();
  for (int j = 0; j < f; ++j)
    if (keep[static_cast<std::size_t>(j)]) estimated_.push_back(j);
  const int e = static_cast<int>(estimated_.size());
  if (e == 0) throw InputError(reader.locationOf("excluded_dofs") + ": every DOF is excluded");
  subset_ = e < f;
  state_ = setup.initial;
  if (formulation == "ali3p") {
    Ali3pOptions ali3p;
    ali3p.linearSolver = linearSolver;
    ali3p.startFromGivenAcceleration = startAcceleration == "given";
    stepper_ = makeAli3p(*model_, ali3p);
  } else {
    stepper_ = makeFormulation(*model_, formulation);
  }
  stepper_->reset();
  PositionSolverOptions kinematicsOptions;
  kinematicsOptions.linearSolver = linearSolver;
  derivatives_ = std::make_unique<KinematicDerivatives>(*model_, kinematicsOptions);
  kinematics_ = std::make_unique<Kinematics>(*model_, kinematicsOptions);
  accelerationSensors_ = sensors_->dependsOnAcceleration();
  phases_ = {};
  update_ = std::make_unique<KalmanUpdate>(2 * e, p);
  update_->setGates(setup.gateChi2);
  update_->setSequential(updateMode == "sequential");
  P_ = Eigen::MatrixXd::Zero(2 * e, 2 * e);
  P_.diagonal().head(e).setConstant(noise.initVarZ);
  P_.diagonal().tail(e).setConstant(noise.initVarZp);
  F_ = Eigen::MatrixXd::Identity(2 * e, 2 * e);
  F_.topRightCorner(e, e).diagonal().setConstant(dt_);
  Qd_ = vanLoanPlantNoise(e, noise.transitionNoiseZp, noise.transitionNoiseZpp, dt_);
  Hfull_.resize(p, 2 * f);
  H_.resize(p, 2 * e);
  hzpp_.resize(p, f);
  hq_.resize(p, n);
  hqp_.resize(p, n);
  hqpp_.resize(p, n);
  scratch_.resize(2 * e, 2 * e);
  variance_ = setup.measurementStd.array().square();
  predicted_.resize(p);
  innovation_.resize(p);
  dx_.resize(2 * e);
  dxFull_ = Eigen::VectorXd::Zero(2 * f);
  zp_.resize(f);
  dq_.resize(n);
  health_ = {};
}

CovarianceLayout ErrorEkf::layout() const {
  CovarianceLayout l;
  const int f = model_->dofCount();
  const int e = static_cast<int>(estimated_.size());
  l.position.assign(static_cast<std::size_t>(f), -1);
  l.velocity.assign(static_cast<std::size_t>(f), -1);
  l.acceleration.assign(static_cast<std::size_t>(f), -1);
  for (int k = 0; k < e; ++k) {
    l.position[static_cast<std::size_t>(estimated_[static_cast<std::size_t>(k)])] = k;
    l.velocity[static_cast<std::size_t>(estimated_[static_cast<std::size_t>(k)])] = e + k;
  }
  return l;
}

namespace {
using PhaseClock = std::chrono::steady_clock;
// Adds the time since `mark` to `total` (seconds) and moves `mark` to now.
void lap(PhaseClock::time_point& mark, double& total) {
  const auto now = PhaseClock::now();
  total += std::chrono::duration<double>(now - mark).count();
  mark = now;
}
}  // namespace

void ErrorEkf::step(const Measurement& measurement) {
  const int f = model_->dofCount();
  const auto& ind = model_->independentIndices();
  const bool timing = phaseTiming_;  // off: four untaken branches per step
  PhaseClock::time_point mark;
  if (timing) mark = PhaseClock::now();
  // 1. Multibody prediction of the filter's model.
  const auto report = stepper_->step(state_, dt_);
  if (!report.converged) ++health_.nonConvergedIterations;
  if (timing) {
    lap(mark, phases_.dynamics);
    phases_.dynamicsIterations += report.iterations;
  }
  // 2. Error-state prediction: δx⁻ = 0, P⁻ = F P Fᵀ + Qd.
  scratch_.noalias() = F_ * P_;
  P_.noalias() = scratch_ * F_.transpose();
  P_ += Qd_;
  // 3. Update with the readings at this instant, linearised at the predicted state. Without
  // acceleration sensors only R and ∂q̇/∂z enter H (the ∂q̈ terms are multiplied by hq̈ = 0).
  dx_.setZero();
  update_->clear();
  if (measurement.any()) {
    if (timing) lap(mark, phases_.update);
    if (accelerationSensors_)
      derivatives_->compute(state_.q, state_.qp, state_.qpp, state_.t);
    else
      derivatives_->computeVelocityLevel(state_.q, state_.qp, state_.t);
    sensors_->measure(state_.q, state_.qp, state_.qpp, predicted_);
    sensors_->jacobians(state_.q, state_.qp, state_.qpp, hq_, hqp_, hqpp_);
    derivatives_->independentJacobians(hq_, hqp_, hqpp_, Hfull_.leftCols(f), Hfull_.rightCols(f), hzpp_);
    if (subset_) {
      const int e = static_cast<int>(estimated_.size());
      for (int k = 0; k < e; ++k) {
        const int j = estimated_[static_cast<std::size_t>(k)];
        H_.col(k) = Hfull_.col(j);
        H_.col(e + k) = Hfull_.col(f + j);
      }
    }
    if (timing) lap(mark, phases_.jacobians);
    sensors_->innovation(measurement.values, predicted_, innovation_);
    update_->apply(P_, subset_ ? H_ : Hfull_, innovation_, variance_, measurement.available, dx_, health_);
  }
  // δx of every DOF (zero for the excluded ones).
  if (subset_) {
    const int e = static_cast<int>(estimated_.size());
    dxFull_.setZero();
    for (int k = 0; k < e; ++k) {
      const int j = estimated_[static_cast<std::size_t>(k)];
      dxFull_[j] = dx_[k];
      dxFull_[f + j] = dx_[e + k];
    }
  } else {
    dxFull_ = dx_;
  }
  if (!isPositiveDefinite(P_, scratch_)) ++health_.notPositiveDefinite;
  if (timing) lap(mark, phases_.update);
  // 4. Correction on the manifold, then the error is reset (implicitly: δx⁻ = 0 next step).
  gather(state_.qp, ind, zp_);
  zp_ += dxFull_.tail(f);
  kinematics_->setTime(state_.t);
  if (positionProblemCorrection_) {
    scatterAdd(dxFull_.head(f), ind, state_.q);
    const auto position = kinematics_->solvePosition(state_.q);
    if (!position.converged) ++health_.nonConvergedIterations;
  } else {
    if (measurement.any()) {
      dq_.noalias() = derivatives_->R() * dxFull_.head(f);
      state_.q += dq_;
    }
    kinematics_->factorizeAt(state_.q);  // R at the corrected q is not needed
  }
  kinematics_->solveVelocity(zp_, state_.qp);
  if (timing) {
    lap(mark, phases_.correction);
    ++phases_.steps;
  }
}

}  // namespace mbobs::filters

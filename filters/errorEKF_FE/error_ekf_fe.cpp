#include "error_ekf_fe.hpp"

#include "choice.hpp"
#include "mbobs/index_ops.hpp"
#include "error_ekf_fe_parameters.hpp"
#include "mbobs/json_reader.hpp"

namespace mbobs::filters {
namespace {
// The formulation is stored by its name, which makeFormulation takes.
const Names<const char*> kFormulations{{"ali3p", "ali3p"}, {"matrixr", "matrixr"}};
const Names<bool> kCorrections{{"first_order", false}, {"position_problem", true}};
}  // namespace

ErrorEkfFeOptions ErrorEkfFeOptions::read(const nlohmann::json& parameters, const std::string& location,
                                          const NoiseParameters& noiseDefaults) {
  JsonReader reader(parameters, location);
  reader.declare(kErrorEkfFeParameters);
  ErrorEkfFeOptions o;
  o.noise = NoiseParameters::read(reader, noiseDefaults);
  const std::string formulation = reader.string("formulation", o.formulation);
  const std::string correction = reader.string("correction", "first_order");
  reader.finish();
  o.formulation = chosen(reader, "formulation", formulation, kFormulations);
  o.positionProblemCorrection = chosen(reader, "correction", correction, kCorrections);
  return o;
}

nlohmann::json ErrorEkfFeOptions::resolved() const {
  nlohmann::json out = nlohmann::json::object();
  noise.writeTo(out);
  out["formulation"] = formulation;
  out["correction"] = nameOf(positionProblemCorrection, kCorrections);
  return out;
}

void ErrorEkfFe::initialize(const FilterSetup& setup) {
  begin(setup);
  const auto options =
      ErrorEkfFeOptions::read(setup.parameters, parametersLocation(), NoiseParameters::defaultsFor(name(), *model_));
  const auto& noise = options.noise;
  requireConstantMassMatrix();
  positionProblemCorrection_ = options.positionProblemCorrection;
  resolved_ = options.resolved();

  const int n = model_->coordinateCount();
  const int f = model_->dofCount();
  const int p = sensors_->dimension();
  layout_ = dofStateLayout(f, true);
  stepper_ = makeFormulation(*model_, options.formulation);
  stepper_->reset();
  stepper_->extraForce().setZero();
  derivatives_ = std::make_unique<KinematicDerivatives>(*model_);
  dynamics_ = std::make_unique<DynamicDerivatives>(*model_);
  kinematics_ = std::make_unique<Kinematics>(*model_);
  update_ = std::make_unique<KalmanUpdate>(3 * f, p);
  update_->setGates(setup.gateChi2);
  P_ = Eigen::MatrixXd::Zero(3 * f, 3 * f);
  P_.diagonal().segment(0, f).setConstant(noise.initVarZ);
  P_.diagonal().segment(f, f).setConstant(noise.initVarZp);
  P_.diagonal().segment(2 * f, f).setConstant(noise.initVarZpp);
  F0_ = Eigen::MatrixXd::Identity(3 * f, 3 * f);
  F0_.block(0, f, f, f).diagonal().setConstant(dt_);
  F0_.block(f, 2 * f, f, f).diagonal().setConstant(dt_);
  F0_.block(0, 2 * f, f, f).diagonal().setConstant(0.5 * dt_ * dt_);
  F_ = F0_;
  Qd_ = Eigen::MatrixXd::Zero(3 * f, 3 * f);
  Qd_.diagonal().segment(2 * f, f).setConstant(noise.transitionNoiseZpp);
  H_.resize(p, 3 * f);
  hq_.resize(p, n);
  hqp_.resize(p, n);
  hqpp_.resize(p, n);
  scratch_.resize(3 * f, 3 * f);
  M_.resize(n, n);
  model_->massMatrix(state_.q, M_);
  MR_.resize(n, f);
  reducedMass_.resize(f, f);
  variance_ = setup.measurementStd.array().square();
  predicted_.resize(p);
  innovation_.resize(p);
  dx_.resize(3 * f);
  zp_.resize(f);
  zpp_.resize(f);
  dq_.resize(n);
  force_.resize(f);
}

Eigen::VectorXd ErrorEkfFe::forceEstimate() const {
  Eigen::VectorXd force(model_->dofCount());
  gather(stepper_->extraForce(), model_->independentIndices(), force);
  return force;
}

void ErrorEkfFe::step(const Measurement& measurement) {
  const int f = model_->dofCount();
  const auto& ind = model_->independentIndices();
  // Transition matrix from the exact dynamic derivatives at the previous estimate.
  dynamics_->compute(state_.q, state_.qp, state_.t, stepper_->extraForce());
  const auto& Az = dynamics_->byPosition();
  const auto& Azp = dynamics_->byVelocity();
  F_ = F0_;
  F_.block(0, 0, f, f) += (0.5 * dt_ * dt_) * Az;
  F_.block(0, f, f, f) += (0.5 * dt_ * dt_) * Azp;
  F_.block(f, 0, f, f) += dt_ * Az;
  F_.block(f, f, f, f) += dt_ * Azp;
  // Multibody prediction with the accumulated force correction.
  const auto report = stepper_->step(state_, dt_);
  if (!report.converged) ++health_.nonConvergedIterations;
  scratch_.noalias() = F_ * P_;
  P_.noalias() = scratch_ * F_.transpose();
  P_ += Qd_;
  dx_.setZero();
  update_->clear();
  if (measurement.any()) {
    derivatives_->compute(state_.q, state_.qp, state_.qpp, state_.t);
    sensors_->measure(state_.q, state_.qp, state_.qpp, predicted_);
    sensors_->jacobians(state_.q, state_.qp, state_.qpp, hq_, hqp_, hqpp_);
    derivatives_->independentJacobians(hq_, hqp_, hqpp_, H_.leftCols(f), H_.middleCols(f, f),
                                       H_.rightCols(f));
    sensors_->innovation(measurement.values, predicted_, innovation_);
    update_->apply(P_, H_, innovation_, variance_, measurement.available, dx_, health_);
  }
  if (!isPositiveDefinite(P_, scratch_)) ++health_.notPositiveDefinite;
  // Corrections: position and velocity on the manifold, acceleration through the force.
  gather(state_.qp, ind, zp_);
  zp_ += dx_.segment(f, f);
  gather(state_.qpp, ind, zpp_);
  zpp_ += dx_.segment(2 * f, f);
  kinematics_->setTime(state_.t);
  if (positionProblemCorrection_) {
    scatterAdd(dx_.head(f), ind, state_.q);
    const auto position = kinematics_->solvePosition(state_.q);
    if (!position.converged) ++health_.nonConvergedIterations;
  } else {
    if (measurement.any()) {
      dq_.noalias() = derivatives_->R() * dx_.head(f);
      state_.q += dq_;
    }
    kinematics_->setConfiguration(state_.q);
  }
  kinematics_->solveVelocity(zp_, state_.qp);
  const auto& R = kinematics_->R();
  MR_.noalias() = M_ * R;
  reducedMass_.noalias() = R.transpose() * MR_;
  force_.noalias() = reducedMass_ * dx_.segment(2 * f, f);
  scatterAdd(force_, ind, stepper_->extraForce());
  kinematics_->solveAcceleration(state_.qp, zpp_, state_.qpp);
}

}  // namespace mbobs::filters

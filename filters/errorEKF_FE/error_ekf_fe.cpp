#include "error_ekf_fe.hpp"

#include <utility>

#include "absolute_state.hpp"
#include "choice.hpp"
#include "full_jacobian_transition.hpp"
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
                                          const NoiseParameters& noiseDefaults,
                                          const std::function<void(JsonReader&)>& variantKeys,
                                          ParameterList declaration) {
  JsonReader reader(parameters, location);
  reader.declare(declaration);
  ErrorEkfFeOptions o;
  o.noise = NoiseParameters::read(reader, noiseDefaults);
  const std::string formulation = reader.string("formulation", o.formulation);
  const std::string correction = reader.string("correction", "first_order");
  if (variantKeys) variantKeys(reader);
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

ErrorEkfFe::ErrorEkfFe(std::string name, bool absoluteState, std::unique_ptr<FePlantNoise> plantNoise)
    : name_(std::move(name)),
      absoluteState_(absoluteState),
      plantNoise_(plantNoise ? std::move(plantNoise) : std::make_unique<WhitePlantNoise>()) {}

void ErrorEkfFe::initialize(const FilterSetup& setup) {
  begin(setup);
  const auto options = ErrorEkfFeOptions::read(
      setup.parameters, parametersLocation(), NoiseParameters::defaultsFor(name(), *model_),
      [this](JsonReader& reader) { plantNoise_->read(reader, *model_, name()); }, plantNoise_->parameters());
  constantMass_ = model_->hasConstantMassMatrix();
  positionProblemCorrection_ = options.positionProblemCorrection;
  resolved_ = options.resolved();
  plantNoise_->writeTo(resolved_);
  keepState_ = absoluteState_ ? &ErrorEkfFe::keepAbsoluteState : &ErrorEkfFe::keepErrorState;
  layout_ = dofStateLayout(model_->dofCount(), true);
  stepper_ = makeFormulation(*model_, options.formulation);
  stepper_->reset();
  stepper_->extraForce().setZero();
  derivatives_ = std::make_unique<KinematicDerivatives>(*model_);
  dynamics_ = std::make_unique<DynamicDerivatives>(*model_);
  kinematics_ = std::make_unique<Kinematics>(*model_);
  sizeWorkspaces(setup, options.noise);
}

void ErrorEkfFe::sizeWorkspaces(const FilterSetup& setup, const NoiseParameters& noise) {
  const int n = model_->coordinateCount();
  const int f = model_->dofCount();
  const int p = sensors_->dimension();
  const int size = 3 * f + plantNoise_->extraStates(f);  // the error state and a noise state, if any
  update_ = std::make_unique<KalmanUpdate>(size, p);
  update_->setGates(setup.gateChi2);
  P_ = Eigen::MatrixXd::Zero(size, size);
  P_.diagonal().segment(0, f).setConstant(noise.initVarZ);
  P_.diagonal().segment(f, f).setConstant(noise.initVarZp);
  P_.diagonal().segment(2 * f, f).setConstant(noise.initVarZpp);
  plantNoise_->initialize(f, noise.transitionNoiseZpp, P_);
  F0_ = Eigen::MatrixXd::Identity(3 * f, 3 * f);
  F0_.block(0, f, f, f).diagonal().setConstant(dt_);
  F0_.block(f, 2 * f, f, f).diagonal().setConstant(dt_);
  F0_.block(0, 2 * f, f, f).diagonal().setConstant(0.5 * dt_ * dt_);
  F_ = F0_;
  H_ = Eigen::MatrixXd::Zero(p, size);  // a noise state's columns stay zero
  hq_.resize(p, n);
  hqp_.resize(p, n);
  hqpp_.resize(p, n);
  scratch_.resize(size, size);
  M_.resize(n, n);
  model_->massMatrix(state_.q, M_);
  MR_.resize(n, f);
  reducedMass_.resize(f, f);
  variance_ = setup.measurementStd.array().square();
  predicted_.resize(p);
  innovation_.resize(p);
  dx_.resize(size);
  prior_.resize(size);
  absolutePrior_.resize(3 * f);
  absolutePosterior_.resize(3 * f);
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
  predict();
  dx_.setZero();
  update_->clear();
  const int applied = measurement.any() ? updateWithReadings(measurement) : 0;
  if (hasPrior_) dx_ += prior_;  // δX⁺ = δX⁻ + Kν
  plantNoise_->corrected(dx_, P_, F_, applied > 0);
  if (!isPositiveDefinite(P_, scratch_)) ++health_.notPositiveDefinite;
  correct(measurement);
}

void ErrorEkfFe::predict() {
  // Transition matrix from the exact dynamic derivatives at the previous estimate.
  dynamics_->compute(state_.q, state_.qp, state_.t, stepper_->extraForce());
  F_ = F0_;
  addFullJacobianTerms(F_, dynamics_->byPosition(), dynamics_->byVelocity(), dt_);
  // Multibody prediction with the accumulated force correction.
  const auto report = stepper_->step(state_, dt_);
  if (!report.converged) ++health_.nonConvergedIterations;
  hasPrior_ = plantNoise_->predict(F_, P_, prior_, scratch_);
}

int ErrorEkfFe::updateWithReadings(const Measurement& measurement) {
  const int f = model_->dofCount();
  derivatives_->compute(state_.q, state_.qp, state_.qpp, state_.t);
  sensors_->measure(state_.q, state_.qp, state_.qpp, predicted_);
  sensors_->jacobians(state_.q, state_.qp, state_.qpp, hq_, hqp_, hqpp_);
  derivatives_->independentJacobians(hq_, hqp_, hqpp_, H_.leftCols(f), H_.middleCols(f, f), H_.middleCols(2 * f, f));
  sensors_->innovation(measurement.values, predicted_, innovation_);
  const int applied = update_->apply(P_, H_, innovation_, variance_, measurement.available, dx_, health_);
  (this->*keepState_)();
  return applied;
}

void ErrorEkfFe::keepAbsoluteState() {
  // X⁻ = [z; ż; z̈] of the multibody step, X⁺ = X⁻ + Kν (the white plant noise: no prior).
  const auto& ind = model_->independentIndices();
  const Eigen::Index f = model_->dofCount();
  for (Eigen::Index k = 0; k < f; ++k) {
    const auto j = static_cast<Eigen::Index>(ind[static_cast<std::size_t>(k)]);
    absolutePrior_[k] = state_.q[j];
    absolutePrior_[f + k] = state_.qp[j];
    absolutePrior_[2 * f + k] = state_.qpp[j];
  }
  throughAbsoluteState(absolutePrior_, dx_, absolutePosterior_);
}

void ErrorEkfFe::correct(const Measurement& measurement) {
  const int f = model_->dofCount();
  const auto& ind = model_->independentIndices();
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
    // A noise state's prior corrects even without readings: R at the prediction then.
    if (!measurement.any() && hasPrior_) derivatives_->computeVelocityLevel(state_.q, state_.qp, state_.t, nullptr);
    if (measurement.any() || hasPrior_) {
      dq_.noalias() = derivatives_->R() * dx_.head(f);
      state_.q += dq_;
    }
    kinematics_->setConfiguration(state_.q);
  }
  kinematics_->solveVelocity(zp_, state_.qp);
  const auto& R = kinematics_->R();
  if (!constantMass_) model_->massMatrix(state_.q, M_);  // M̄ at the corrected q
  MR_.noalias() = M_ * R;
  reducedMass_.noalias() = R.transpose() * MR_;
  force_.noalias() = reducedMass_ * dx_.segment(2 * f, f);
  scatterAdd(force_, ind, stepper_->extraForce());
  kinematics_->solveAcceleration(state_.qp, zpp_, state_.qpp);
}

}  // namespace mbobs::filters

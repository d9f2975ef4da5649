#include "dekf.hpp"

#include "dekf_parameters.hpp"
#include "mbobs/json_reader.hpp"

namespace mbobs::filters {
namespace {
// Element loops instead of q(indices) views: an Eigen view indexed by a std::vector copies the
// vector, which would allocate at every step.
void setIndependent(VectorRef q, const std::vector<int>& ind, ConstVectorRef z) {
  for (std::size_t i = 0; i < ind.size(); ++i) q[ind[i]] = z[static_cast<Eigen::Index>(i)];
}
}  // namespace

void Dekf::initialize(const FilterSetup& setup) {
  begin(setup);
  JsonReader reader(setup.parameters, parametersLocation());
  reader.declare(kDekfParameters);
  const auto noise = NoiseParameters::read(reader, NoiseParameters::defaultsFor(name(), *model_),
                                           NoiseParameters::dofStateKeys());
  reader.finish();
  noise.writeTo(resolved_);

  const int n = model_->coordinateCount();
  const int f = model_->dofCount();
  const int p = sensors_->dimension();
  requireStdPerChannel(setup);
  layout_ = dofStateLayout(f);
  accelerations_ = makeMatrixR(*model_);
  kinematics_ = std::make_unique<Kinematics>(*model_);
  derivatives_ = std::make_unique<KinematicDerivatives>(*model_);
  update_ = std::make_unique<KalmanUpdate>(2 * f, p);
  update_->setGates(setup.gateChi2);
  P_ = Eigen::MatrixXd::Zero(2 * f, 2 * f);
  const auto perDof = noise.dofState(*model_);
  P_.diagonal().head(f) = perDof.initVarZ;
  P_.diagonal().tail(f) = perDof.initVarZp;
  F_ = Eigen::MatrixXd::Identity(2 * f, 2 * f);
  F_.topRightCorner(f, f).diagonal().setConstant(dt_);
  Qd_ = vanLoanPlantNoise(perDof.qa, perDof.qb, dt_);
  H_.resize(p, 2 * f);
  hzpp_.resize(p, f);
  hq_.resize(p, n);
  hqp_.resize(p, n);
  hqpp_.resize(p, n);
  scratch_.resize(2 * f, 2 * f);
  variance_ = setup.measurementStd.array().square();
  predicted_.resize(p);
  innovation_.resize(p);
  dx_.resize(2 * f);
  x_.resize(2 * f);
  updatedThisStep_ = false;
}

Eigen::VectorXd Dekf::lastInnovation() const {
  if (!updatedThisStep_) return {};
  return update_->appliedInnovation();
}

void Dekf::completeState(ConstVectorRef zp) {
  kinematics_->setTime(state_.t);  // driving constraints Φ(q) = b(t)
  const auto position = kinematics_->solvePosition(state_.q);
  if (!position.converged) ++health_.nonConvergedIterations;
  kinematics_->solveVelocity(zp, state_.qp);
  accelerations_->accelerations(state_.q, state_.qp, state_.t, state_.qpp);
}

void Dekf::step(const Measurement& measurement) {
  const int f = model_->dofCount();
  const auto& ind = model_->independentIndices();
  // 1. Covariance prediction with the constant Euler transition.
  scratch_.noalias() = F_ * P_;
  P_.noalias() = scratch_ * F_.transpose();
  P_ += Qd_;
  // 2. State prediction by forward Euler with the previous z̈.
  for (int i = 0; i < f; ++i) {
    const int c = ind[static_cast<std::size_t>(i)];
    x_[i] = state_.q[c] + dt_ * state_.qp[c];
    x_[f + i] = state_.qp[c] + dt_ * state_.qpp[c];
  }
  state_.t += dt_;
  // 3. Update at X⁻ (eval_sensors_at_X_less = 1).
  updatedThisStep_ = false;
  if (measurement.any()) {
    setIndependent(state_.q, ind, x_.head(f));
    completeState(x_.tail(f));
    derivatives_->compute(state_.q, state_.qp, state_.qpp, state_.t);
    sensors_->measure(state_.q, state_.qp, state_.qpp, predicted_);
    sensors_->jacobians(state_.q, state_.qp, state_.qpp, hq_, hqp_, hqpp_);
    derivatives_->independentJacobians(hq_, hqp_, hqpp_, H_.leftCols(f), H_.rightCols(f), hzpp_);
    sensors_->innovation(measurement.values, predicted_, innovation_);
    const int applied = update_->apply(P_, H_, innovation_, variance_, measurement.available, dx_, health_);
    updatedThisStep_ = applied > 0;
    x_ += dx_;
  }
  if (!isPositiveDefinite(P_, scratch_)) ++health_.notPositiveDefinite;
  // 4. The full state at X⁺ (matrix-R accelerations).
  setIndependent(state_.q, ind, x_.head(f));
  completeState(x_.tail(f));
}

}  // namespace mbobs::filters

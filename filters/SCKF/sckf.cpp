#include "sckf.hpp"

#include <cmath>

#include "full_state_options.hpp"
#include "small_cholesky.hpp"
#include "mbobs/independent_constraints.hpp"
#include "sckf_parameters.hpp"

namespace mbobs::filters {
namespace {
const FullStateOptions::Keys kKeys{"max_constraint_iterations", 5, "constraint_noise_ratio", 0.1,
                                   "constraint_noise_decay", 10.0, kSckfParameters};
}  // namespace

void Sckf::initialize(const FilterSetup& setup) {
  begin(setup);
  // Redundant rows would make D P Dᵀ singular: the constraints through independent rows.
  model_ = &independentConstraintsOf(*model_, state_.q, independentRows_);
  options_ = FullStateOptions::read(setup.parameters, parametersLocation(), NoiseParameters::defaultsFor(name(), *model_), kKeys);
  resolved_ = options_.resolved(kKeys);

  const int n = model_->coordinateCount();
  const int m = model_->constraintCount();
  const int p = sensors_->dimension();
  layout_ = fullStateLayout(*model_);
  accelerations_ = makeMatrixR(*model_);
  residuals_.initialize(*model_);
  update_ = std::make_unique<KalmanUpdate>(2 * n, p);
  update_->setGates(setup.gateChi2);
  plantNoise_.initialize(*model_, options_.noise, options_.dependentNoise, dt_);
  P_ = plantNoise_.initialCovariance();
  H_.resize(p, 2 * n);
  hqpp_.resize(p, n);
  D_ = Eigen::MatrixXd::Zero(2 * m, 2 * n);
  DP_.resize(2 * m, 2 * n);
  S_.resize(2 * m, 2 * m);
  xi_.resize(2 * m, 2 * m);
  Kt_.resize(2 * m, 2 * n);
  scratch_.resize(2 * n, 2 * n);
  variance_ = setup.measurementStd.array().square();
  predicted_.resize(p);
  innovation_.resize(p);
  dx_.resize(2 * n);
  r_.resize(2 * m);
  appliedLastStep_ = false;
}

void Sckf::evaluateConstraints() {
  const int n = model_->coordinateCount();
  const int m = model_->constraintCount();
  residuals_.position(state_.q, r_.head(m));
  model_->constraintJacobian(state_.q, D_.topLeftCorner(m, n));
  model_->constraintVelocityJacobian(state_.q, state_.qp, D_.bottomLeftCorner(m, n));
  D_.bottomRightCorner(m, n) = D_.topLeftCorner(m, n);
  r_.tail(m).noalias() = D_.topLeftCorner(m, n) * state_.qp;
  residuals_.offsetVelocity(r_.tail(m));
}

void Sckf::step(const Measurement& measurement) {
  const int n = model_->coordinateCount();
  // 1. Covariance prediction with the plant noise at the previous estimate.
  plantNoise_.predict(state_.q, P_, P_);
  // 2. Forward-Euler prediction of [q; q̇]; q̈ stays the previous step's.
  state_.q += dt_ * state_.qp;
  state_.qp += dt_ * state_.qpp;
  state_.t += dt_;
  residuals_.setTime(state_.t);
  // 3. Readings, linearised at (q⁻, q̇⁻, q̈_prev).
  appliedLastStep_ = false;
  if (measurement.any()) {
    sensors_->measure(state_.q, state_.qp, state_.qpp, predicted_);
    sensors_->jacobians(state_.q, state_.qp, state_.qpp, H_.leftCols(n), H_.rightCols(n), hqpp_);
    sensors_->innovation(measurement.values, predicted_, innovation_);
    if (update_->apply(P_, H_, innovation_, variance_, measurement.available, dx_, health_) > 0) {
      appliedLastStep_ = true;
      state_.q += dx_.head(n);
      state_.qp += dx_.tail(n);
    }
  }
  // 4. Constraints as measurements with decaying fictitious noise.
  accelerations_->accelerations(state_.q, state_.qp, state_.t, state_.qpp);
  evaluateConstraints();
  if (r_.norm() > options_.constraintTolerance) {
    DP_.noalias() = D_ * P_;
    xi_.noalias() = DP_ * D_.transpose();
    xi_ *= options_.constraintNoise;
    const double decay = std::exp(-options_.constraintNoiseDecay);
    for (int iteration = 0; r_.norm() > options_.constraintTolerance && iteration < options_.maxIterations; ++iteration) {
      if (iteration > 0) DP_.noalias() = D_ * P_;
      S_.noalias() = DP_ * D_.transpose();
      S_ += xi_;
      if (!choleskyInPlace(S_)) {
        ++health_.notPositiveDefinite;
        break;
      }
      // Kᵀ = (D P Dᵀ + ξ)⁻¹ D P;  X ← X − K r;  P ← P − K D P.
      Kt_ = DP_;
      choleskySolveInPlace(S_, Kt_);
      dx_.noalias() = Kt_.transpose() * r_;
      state_.q -= dx_.head(n);
      state_.qp -= dx_.tail(n);
      P_.noalias() -= Kt_.transpose() * DP_;
      symmetrize(P_);
      xi_ *= decay;
      accelerations_->accelerations(state_.q, state_.qp, state_.t, state_.qpp);
      evaluateConstraints();
    }
    if (r_.norm() > options_.constraintTolerance) ++health_.nonConvergedIterations;
  }
  if (!isPositiveDefinite(P_, scratch_)) ++health_.notPositiveDefinite;
}

}  // namespace mbobs::filters

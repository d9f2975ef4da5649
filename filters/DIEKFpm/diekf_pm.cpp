#include "diekf_pm.hpp"

#include <cmath>
#include <limits>

#include "diekf_pm_parameters.hpp"
#include "full_state_options.hpp"
#include "small_cholesky.hpp"
#include "mbobs/independent_constraints.hpp"

namespace mbobs::filters {
namespace {
const FullStateOptions::Keys kKeys{"max_iterations", 2000, "perfect_measurement_variance", 1e-3,
                                   "perfect_measurement_decay", 1.0, kDiekfPmParameters};
}  // namespace

void DiekfPm::initialize(const FilterSetup& setup) {
  refuseGates(setup);
  begin(setup);
  // Redundant rows would make D P Dᵀ singular: the constraints through independent rows.
  model_ = &independentConstraintsOf(*model_, state_.q, independentRows_);
  options_ = FullStateOptions::read(setup.parameters, parametersLocation(), NoiseParameters::defaultsFor(name(), *model_), kKeys);
  resolved_ = options_.resolved(kKeys);

  const int n = model_->coordinateCount();
  const int m = model_->constraintCount();
  const int p = sensors_->dimension();
  const int rows = p + 2 * m;
  layout_ = fullStateLayout(*model_);
  accelerations_ = makeMatrixR(*model_);
  residuals_.initialize(*model_);
  channels_.assign(static_cast<std::size_t>(p), 0);
  appliedChannels_ = 0;
  plantNoise_.initialize(*model_, options_.noise, options_.dependentNoise, dt_);
  P_ = plantNoise_.initialCovariance();
  Pm_.resize(2 * n, 2 * n);
  hq_.resize(p, n);
  hqp_.resize(p, n);
  hqpp_.resize(p, n);
  H_ = Eigen::MatrixXd::Zero(rows, 2 * n);
  HP_.resize(rows, 2 * n);
  S_.resize(rows, rows);
  Kt_.resize(rows, 2 * n);
  scratch_.resize(2 * n, 2 * n);
  Xm_.resize(2 * n);
  X_.resize(2 * n);
  dX_.resize(2 * n);
  v_.resize(rows);
  cov_.resize(rows);
  variance_ = setup.measurementStd.array().square();
  predicted_.resize(p);
  fullInnovation_ = Eigen::VectorXd::Zero(p);
  innovation_ = Eigen::VectorXd::Zero(p);
  phi_.resize(m);
  c_.resize(2 * m);
}

void DiekfPm::step(const Measurement& measurement) {
  const int n = model_->coordinateCount();
  const int m = model_->constraintCount();
  // 1. Prediction.
  plantNoise_.predict(state_.q, P_, Pm_);
  Xm_.head(n) = state_.q + dt_ * state_.qp;
  Xm_.tail(n) = state_.qp + dt_ * state_.qpp;
  state_.t += dt_;
  residuals_.setTime(state_.t);
  // The channels with a finite reading at this step.
  const int k = finiteReadings(measurement, channels_.data(), health_);
  const int rows = k + 2 * m;
  for (int j = 0; j < k; ++j) cov_[j] = variance_[channels_[static_cast<std::size_t>(j)]];
  auto H = H_.topRows(rows);
  auto HP = HP_.topRows(rows);
  auto v = v_.head(rows);
  // 2. Iterated EKF with the constraints as perfect measurements.
  X_ = Xm_;
  bool haveGain = false;
  double err = std::numeric_limits<double>::infinity();
  int iteration = 0;
  while (err > options_.constraintTolerance && iteration < options_.maxIterations) {
    ++iteration;
    state_.q = X_.head(n);
    state_.qp = X_.tail(n);
    accelerations_->accelerations(state_.q, state_.qp, state_.t, state_.qpp);
    stackRows(k, iteration, measurement);
    err = c_.norm();
    HP.noalias() = H * Pm_;
    Eigen::Ref<Eigen::MatrixXd> S = S_.topLeftCorner(rows, rows);
    S.triangularView<Eigen::Lower>() = HP * H.transpose();  // the factorization reads only this triangle
    S.diagonal() += cov_.head(rows);
    if (!choleskyInPlace(S)) {
      ++health_.notPositiveDefinite;
      haveGain = false;  // no consistent gain for the covariance: keep P⁻
      break;
    }
    // X ← X⁻ + K (ν − H (X⁻ − X)) = X⁻ + (H P⁻)ᵀ S⁻¹ (ν − H (X⁻ − X)): one solve for a vector
    // per iteration; the gain itself only for the covariance, from the last factor.
    dX_ = Xm_ - X_;
    v.noalias() -= H * dX_;
    choleskySolveInPlace(S, v);
    X_ = Xm_;
    X_.noalias() += HP.transpose() * v;
    haveGain = true;
  }
  if (err > options_.constraintTolerance && iteration >= options_.maxIterations) ++health_.nonConvergedIterations;
  updateCovariance(haveGain, k, rows);
  state_.q = X_.head(n);
  state_.qp = X_.tail(n);
  accelerations_->accelerations(state_.q, state_.qp, state_.t, state_.qpp);
  if (!isPositiveDefinite(P_, scratch_)) ++health_.notPositiveDefinite;
}

void DiekfPm::stackRows(int k, int iteration, const Measurement& measurement) {
  const int n = model_->coordinateCount();
  const int m = model_->constraintCount();
  auto H = H_.topRows(k + 2 * m);
  // Constraint rows: [Φq 0; (Φq q̇)_q Φq] and c = [Φ − b; Φq q̇ − ḃ].
  residuals_.position(state_.q, c_.head(m));
  model_->constraintJacobian(state_.q, H.block(k, 0, m, n));
  H.block(k, n, m, n).setZero();  // may hold a reading row of a step with more channels
  model_->constraintVelocityJacobian(state_.q, state_.qp, H.block(k + m, 0, m, n));
  H.block(k + m, n, m, n) = H.block(k, 0, m, n);
  c_.tail(m).noalias() = H.block(k, 0, m, n) * state_.qp;
  residuals_.offsetVelocity(c_.tail(m));
  v_.segment(k, 2 * m) = -c_;
  cov_.segment(k, 2 * m).setConstant(options_.constraintNoise * std::exp(-options_.constraintNoiseDecay * iteration));
  if (k == 0) return;
  sensors_->measure(state_.q, state_.qp, state_.qpp, predicted_);
  sensors_->jacobians(state_.q, state_.qp, state_.qpp, hq_, hqp_, hqpp_);
  sensors_->innovation(measurement.values, predicted_, fullInnovation_);
  for (int j = 0; j < k; ++j) {
    const int c = channels_[static_cast<std::size_t>(j)];
    H.row(j).head(n) = hq_.row(c);
    H.row(j).tail(n) = hqp_.row(c);
    v_[j] = innovation_[j] = fullInnovation_[c];
  }
}

void DiekfPm::updateCovariance(bool haveGain, int k, int rows) {
  // 3. Covariance with the last gain, Kᵀ = S⁻¹ H P⁻ (none: P⁻ kept).
  P_ = Pm_;
  if (!haveGain) {
    appliedChannels_ = 0;
    return;
  }
  auto Kt = Kt_.topRows(rows);
  auto HP = HP_.topRows(rows);
  Kt = HP;
  choleskySolveInPlace(S_.topLeftCorner(rows, rows), Kt);
  P_.noalias() -= Kt.transpose() * HP;
  symmetrize(P_);
  appliedChannels_ = k;
  if (k > 0) ++health_.updates;
}

}  // namespace mbobs::filters

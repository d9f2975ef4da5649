#include "dekf_projections.hpp"

#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Cholesky>
#include <nlohmann/json.hpp>

#include "mbobs/error.hpp"
#include "mbobs/independent_constraints.hpp"
#include "dekf_projections_parameters.hpp"
#include "mbobs/json_reader.hpp"
#include "choice.hpp"
#include "positive_integer.hpp"

namespace mbobs::filters {

namespace {
// The entry the reference adds to every element of h_q in the projection weight.
constexpr double kReferenceJacobianOffset = 1e-4;
const Names<bool> kProjection{{"joint", false}, {"reference", true}};
}  // namespace

DekfProjectionsOptions DekfProjectionsOptions::read(const nlohmann::json& parameters, const std::string& location,
                                                    const NoiseParameters& noiseDefaults) {
  JsonReader reader(parameters, location);
  reader.declare(kDekfProjectionsParameters);
  DekfProjectionsOptions o;
  o.noise = NoiseParameters::read(reader, noiseDefaults);
  const std::string projection = reader.string("projection", "joint");
  o.projectionTolerance = reader.positiveNumber("projection_tolerance", o.projectionTolerance);
  o.maxProjectionIterations = positiveInteger(reader, "max_projection_iterations", o.maxProjectionIterations);
  o.sensorWeight = reader.nonNegativeNumber("projection_sensor_weight", o.sensorWeight);
  o.referenceJacobianOffset = reader.boolean("reference_jacobian_offset", o.referenceJacobianOffset);
  o.referenceFailWithoutReadings = reader.boolean("reference_fail_without_readings", o.referenceFailWithoutReadings);
  reader.finish();
  o.referenceProjection = chosen(reader, "projection", projection, kProjection);
  return o;
}

nlohmann::json DekfProjectionsOptions::resolved() const {
  nlohmann::json out = nlohmann::json::object();
  noise.writeTo(out);
  out["projection"] = nameOf(referenceProjection, kProjection);
  out["projection_tolerance"] = projectionTolerance;
  out["max_projection_iterations"] = maxProjectionIterations;
  out["projection_sensor_weight"] = sensorWeight;
  out["reference_jacobian_offset"] = referenceJacobianOffset;
  out["reference_fail_without_readings"] = referenceFailWithoutReadings;
  return out;
}

void DekfProjections::initialize(const FilterSetup& setup) {
  refuseGates(setup);
  begin(setup);
  // Redundant rows would make D P Dᵀ singular: the constraints through independent rows.
  model_ = &independentConstraintsOf(*model_, state_.q, independentRows_);
  options_ = DekfProjectionsOptions::read(setup.parameters, parametersLocation(),
                                          NoiseParameters::defaultsFor(name(), *model_));
  resolved_ = options_.resolved();
  requireStdPerChannel(setup);
  const int n = model_->coordinateCount();
  const int m = model_->constraintCount();
  const int p = sensors_->dimension();
  layout_ = fullStateLayout(*model_);
  accelerations_ = makeMatrixR(*model_);
  residuals_.initialize(*model_);
  update_ = std::make_unique<KalmanUpdate>(2 * n, p);
  P_ = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  P_.diagonal().head(n).setConstant(options_.noise.initVarZ);
  P_.diagonal().tail(n).setConstant(options_.noise.initVarZp);
  F_ = Eigen::MatrixXd::Identity(2 * n, 2 * n);
  F_.topRightCorner(n, n).diagonal().setConstant(dt_);
  Qd_.resize(2 * n);
  Qd_.head(n).setConstant(options_.noise.transitionNoiseZ * dt_);
  Qd_.tail(n).setConstant(options_.noise.transitionNoiseZp * dt_);
  scratch_.resize(2 * n, 2 * n);
  H_ = Eigen::MatrixXd::Zero(p, 2 * n);
  hq_.resize(p, n);
  hqp_.resize(p, n);
  hqpp_.resize(p, n);
  rows_.resize(p, n);
  rowsP_.resize(p, n);
  small_.resize(p, p);
  smallK_.resize(p, n);
  sigma_.resize(n, n);
  sigmaV_.resize(n, n);
  D_.resize(m, n);
  SD_.resize(n, m);
  A_.resize(m, m);
  gain_.resize(n, m);
  Tq_.resize(n, n);
  Tv_.resize(n, n);
  block_.resize(n, n);
  Dj_ = Eigen::MatrixXd::Zero(2 * m, 2 * n);
  PD_.resize(2 * n, 2 * m);
  Aj_.resize(2 * m, 2 * m);
  Gj_.resize(2 * n, 2 * m);
  c_.resize(2 * m);
  dofP_.resize(2 * model_->dofCount(), 2 * model_->dofCount());
  dofScratch_.resizeLike(dofP_);
  variance_ = setup.measurementStd.array().square();
  predicted_.resize(p);
  innovation_.resize(p);
  dx_.resize(2 * n);
  x_.resize(2 * n);
  phi_.resize(m);
  y_.resize(m);
  updated_ = false;
  lastIterations_ = 0;
}

Eigen::VectorXd DekfProjections::lastInnovation() const {
  if (!updated_) return {};
  return update_->appliedInnovation();
}

double DekfProjections::lastNis() const {
  return updated_ ? update_->nis() : std::numeric_limits<double>::quiet_NaN();
}

bool DekfProjections::projectionGain(const Eigen::MatrixXd& S) {
  SD_.noalias() = S * D_.transpose();
  A_.noalias() = D_ * SD_;
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(A_);
  if (llt.info() != Eigen::Success || !llt.matrixLLT().allFinite()) return false;
  gain_.transpose() = SD_.transpose();
  llt.solveInPlace(gain_.transpose());  // gainᵀ = A⁻¹ (S Dᵀ)ᵀ, A and S symmetric
  return true;
}

void DekfProjections::projectionWeight(const Measurement& measurement) {
  const int n = model_->coordinateCount();
  sigma_ = P_.topLeftCorner(n, n);
  if (options_.sensorWeight <= 0.0) return;
  int k = 0;
  for (Eigen::Index c = 0; c < measurement.values.size(); ++c) {
    if (!measurement.available[c] || !std::isfinite(measurement.values[c])) continue;
    rows_.row(k) = hq_.row(c);
    if (options_.referenceJacobianOffset) rows_.row(k).array() += kReferenceJacobianOffset;
    ++k;
  }
  if (k == 0) return;
  // Σ = (P⁻¹ + hᵀ w h)⁻¹ = P − P hᵀ (h P hᵀ + I/w)⁻¹ h P.
  auto h = rows_.topRows(k);
  auto hP = rowsP_.topRows(k);
  auto Kt = smallK_.topRows(k);
  hP.noalias() = h * sigma_;
  Eigen::Ref<Eigen::MatrixXd> S = small_.topLeftCorner(k, k);
  S.noalias() = hP * h.transpose();
  S.diagonal().array() += 1.0 / options_.sensorWeight;
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(S);
  if (llt.info() != Eigen::Success) return;  // keep Σ = P_qq
  Kt = hP;
  llt.solveInPlace(Kt);
  sigma_.noalias() -= hP.transpose() * Kt;
}

void DekfProjections::project() {
  const int n = model_->coordinateCount();
  double residual = std::numeric_limits<double>::infinity();
  int passes = 0;
  for (;;) {
    residuals_.position(state_.q, phi_);
    residual = phi_.norm();
    if (residual <= options_.projectionTolerance || passes >= options_.maxProjectionIterations) break;
    model_->constraintJacobian(state_.q, D_);
    if (!projectionGain(sigma_)) {
      ++health_.notPositiveDefinite;
      break;
    }
    state_.q.noalias() -= gain_ * phi_;
    ++passes;
  }
  lastIterations_ = passes;
  if (!(residual <= options_.projectionTolerance)) ++health_.nonConvergedIterations;
  // Covariances with D at the projected q: P_qq ← T_q Σ, P_q̇q̇ ← T_v Σ_v, P_qq̇ ← T_q P_qq̇ T_vᵀ.
  model_->constraintJacobian(state_.q, D_);
  Tq_.setIdentity();
  if (projectionGain(sigma_)) Tq_.noalias() -= gain_ * D_;
  sigmaV_ = P_.bottomRightCorner(n, n);
  Tv_.setIdentity();
  if (projectionGain(sigmaV_)) {
    y_.noalias() = D_ * state_.qp;
    residuals_.offsetVelocity(y_);
    state_.qp.noalias() -= gain_ * y_;
    Tv_.noalias() -= gain_ * D_;
  }
  P_.topLeftCorner(n, n).noalias() = Tq_ * sigma_;
  P_.bottomRightCorner(n, n).noalias() = Tv_ * sigmaV_;
  block_.noalias() = Tq_ * P_.topRightCorner(n, n);
  P_.topRightCorner(n, n).noalias() = block_ * Tv_.transpose();
  P_.bottomLeftCorner(n, n) = P_.topRightCorner(n, n).transpose();
  symmetrize(P_);
}

double DekfProjections::jointConstraints() {
  const int n = model_->coordinateCount();
  const int m = model_->constraintCount();
  residuals_.position(state_.q, c_.head(m));
  const double residual = c_.head(m).norm();
  model_->constraintJacobian(state_.q, Dj_.topLeftCorner(m, n));
  model_->constraintVelocityJacobian(state_.q, state_.qp, Dj_.bottomLeftCorner(m, n));
  Dj_.bottomRightCorner(m, n) = Dj_.topLeftCorner(m, n);
  c_.tail(m).noalias() = Dj_.topLeftCorner(m, n) * state_.qp;
  residuals_.offsetVelocity(c_.tail(m));
  return residual;
}

void DekfProjections::projectJoint() {
  const int n = model_->coordinateCount();
  int passes = 0;
  bool factored = false;
  for (;;) {
    const double residual = jointConstraints();
    if ((passes > 0 && residual <= options_.projectionTolerance) || passes >= options_.maxProjectionIterations) {
      if (!(residual <= options_.projectionTolerance)) ++health_.nonConvergedIterations;
      break;
    }
    // X ← X − P Dᵀ (D P Dᵀ)⁻¹ c with P fixed over the passes.
    PD_.noalias() = P_ * Dj_.transpose();
    Aj_.noalias() = Dj_ * PD_;
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(Aj_);
    factored = llt.info() == Eigen::Success && llt.matrixLLT().allFinite();
    if (!factored) {
      ++health_.notPositiveDefinite;
      break;
    }
    Gj_.transpose() = PD_.transpose();
    llt.solveInPlace(Gj_.transpose());
    state_.q.noalias() -= Gj_.topRows(n) * c_;
    state_.qp.noalias() -= Gj_.bottomRows(n) * c_;
    ++passes;
  }
  lastIterations_ = passes;
  if (!factored) return;
  // P ← P − P Dᵀ (D P Dᵀ)⁻¹ D P with D at the last linearisation point.
  scratch_.noalias() = Gj_ * PD_.transpose();
  P_ -= scratch_;
  symmetrize(P_);
}

void DekfProjections::step(const Measurement& measurement) {
  const int n = model_->coordinateCount();
  // 1. Prediction.
  scratch_.noalias() = F_ * P_;
  P_.noalias() = scratch_ * F_.transpose();
  P_.diagonal() += Qd_;
  state_.q += dt_ * state_.qp;
  state_.qp += dt_ * state_.qpp;
  state_.t += dt_;
  residuals_.setTime(state_.t);
  accelerations_->accelerations(state_.q, state_.qp, state_.t, state_.qpp);
  // 2. Update at X⁻ with the full-coordinate Jacobians.
  updated_ = false;
  if (measurement.any()) {
    sensors_->measure(state_.q, state_.qp, state_.qpp, predicted_);
    sensors_->jacobians(state_.q, state_.qp, state_.qpp, hq_, hqp_, hqpp_);
    H_.leftCols(n) = hq_;
    H_.rightCols(n) = hqp_;
    sensors_->innovation(measurement.values, predicted_, innovation_);
    const int applied = update_->apply(P_, H_, innovation_, variance_, measurement.available, dx_, health_);
    updated_ = applied > 0;
    state_.q += dx_.head(n);
    state_.qp += dx_.tail(n);
  } else if (options_.referenceFailWithoutReadings) {
    throw NumericalError("filter 'DEKFprojections': no reading at t = " + std::to_string(state_.t) +
                         " s; reference_fail_without_readings reproduces the toolbox, whose projection "
                         "weight needs the sensor Jacobian of a reading");
  } else {
    update_->clear();
  }
  // 3.–4. Projections onto the constraints.
  if (options_.referenceProjection) {
    projectionWeight(measurement);
    project();
  } else {
    projectJoint();
  }
  // 5. Accelerations at the projected state.
  accelerations_->accelerations(state_.q, state_.qp, state_.t, state_.qpp);
  // The DOF block only: a projected P is singular across the constraints.
  const auto dofs = static_cast<int>(layout_.position.size());
  for (int i = 0; i < 2 * dofs; ++i)
    for (int j = 0; j < 2 * dofs; ++j)
      dofP_(i, j) = P_(i < dofs ? layout_.position[i] : layout_.velocity[i - dofs],
                       j < dofs ? layout_.position[j] : layout_.velocity[j - dofs]);
  if (!isPositiveDefinite(dofP_, dofScratch_)) ++health_.notPositiveDefinite;
}

}  // namespace mbobs::filters

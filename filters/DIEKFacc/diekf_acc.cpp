#include "diekf_acc.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <nlohmann/json.hpp>

#include "diekf_acc_parameters.hpp"
#include "mbobs/json_reader.hpp"
#include "positive_integer.hpp"

namespace mbobs::filters {

DiekfAccOptions DiekfAccOptions::read(const nlohmann::json& parameters, const std::string& location,
                                      const NoiseParameters& noiseDefaults) {
  JsonReader reader(parameters, location);
  reader.declare(kDiekfAccParameters);
  DiekfAccOptions o;
  o.noise = NoiseParameters::read(reader, noiseDefaults);
  o.accelerationStd = reader.positiveNumber("acceleration_sensor_std", o.accelerationStd);
  o.maxIterations = positiveInteger(reader, "max_iterations", o.maxIterations);
  o.iterationTolerance = reader.positiveNumber("iteration_tolerance", o.iterationTolerance);
  o.virtualSensorWithoutReadings = reader.boolean("virtual_sensor_without_readings", o.virtualSensorWithoutReadings);
  reader.finish();
  return o;
}

nlohmann::json DiekfAccOptions::resolved() const {
  nlohmann::json out = nlohmann::json::object();
  noise.writeTo(out);
  out["acceleration_sensor_std"] = accelerationStd;
  out["max_iterations"] = maxIterations;
  out["iteration_tolerance"] = iterationTolerance;
  out["virtual_sensor_without_readings"] = virtualSensorWithoutReadings;
  return out;
}

void DiekfAcc::initialize(const FilterSetup& setup) {
  refuseGates(setup);
  begin(setup);
  options_ = DiekfAccOptions::read(setup.parameters, parametersLocation(), NoiseParameters::defaultsFor(name(), *model_));
  resolved_ = options_.resolved();
  requireStdPerChannel(setup);
  const int n = model_->coordinateCount();
  const int f = model_->dofCount();
  const int p = sensors_->dimension();
  const int rows = p + f;
  layout_ = dofStateLayout(f, true);
  accelerations_ = makeMatrixR(*model_);
  derivatives_ = std::make_unique<KinematicDerivatives>(*model_);
  channels_.assign(static_cast<std::size_t>(p), 0);
  const auto& noise = options_.noise;
  P_ = Eigen::MatrixXd::Zero(3 * f, 3 * f);
  P_.diagonal() << Eigen::VectorXd::Constant(f, noise.initVarZ), Eigen::VectorXd::Constant(f, noise.initVarZp),
      Eigen::VectorXd::Constant(f, noise.initVarZpp);
  Qd_.resize(3 * f);
  Qd_ << Eigen::VectorXd::Constant(f, noise.transitionNoiseZ * dt_),
      Eigen::VectorXd::Constant(f, noise.transitionNoiseZp * dt_),
      Eigen::VectorXd::Constant(f, noise.transitionNoiseZpp * dt_);
  F_ = Eigen::MatrixXd::Identity(3 * f, 3 * f);
  F_.block(0, f, f, f).diagonal().setConstant(dt_);
  F_.block(f, 2 * f, f, f).diagonal().setConstant(dt_);
  Pm_.resize(3 * f, 3 * f);
  scratch_.resize(3 * f, 3 * f);
  for (auto* m : {&hq_, &hqp_, &hqpp_}) m->resize(p, n);
  for (auto* m : {&hz_, &hzp_, &hzpp_}) m->resize(p, f);
  H_ = Eigen::MatrixXd::Zero(rows, 3 * f);
  HP_.resize(rows, 3 * f);
  S_.resize(rows, rows);
  Kt_.resize(rows, 3 * f);
  Sy_.resize(p, p);
  X_.resize(3 * f);
  const auto& ind = model_->independentIndices();
  for (int i = 0; i < f; ++i) {
    const int c = ind[static_cast<std::size_t>(i)];
    X_[i] = state_.q[c];
    X_[f + i] = state_.qp[c];
    X_[2 * f + i] = state_.qpp[c];
  }
  for (auto* v : {&Xm_, &Xi_, &dX_}) v->resize(3 * f);
  v_.resize(rows);
  cov_.resize(rows);
  cov_.tail(f).setConstant(options_.accelerationStd * options_.accelerationStd);
  variance_ = setup.measurementStd.array().square();
  predicted_.resize(p);
  fullInnovation_ = Eigen::VectorXd::Zero(p);
  priorInnovation_ = Eigen::VectorXd::Zero(p);
  white_.resize(p);
  qppModel_.resize(n);
  applied_ = 0;
  lastIterations_ = 0;
  nis_ = std::numeric_limits<double>::quiet_NaN();
}

void DiekfAcc::completeState(const Eigen::VectorXd& x) {
  const int f = model_->dofCount();
  const auto& ind = model_->independentIndices();
  for (int i = 0; i < f; ++i) state_.q[ind[static_cast<std::size_t>(i)]] = x[i];
  auto& kinematics = derivatives_->kinematics();
  kinematics.setTime(state_.t);  // Φ(q) = b(t), Φq q̇ = ḃ, Φq q̈ = b̈ − Φ̇q q̇ at the state's time
  if (!kinematics.solvePosition(state_.q).converged) ++health_.nonConvergedIterations;
  kinematics.solveVelocity(x.segment(f, f), state_.qp);
  kinematics.solveAcceleration(state_.qp, x.tail(f), state_.qpp);
}

void DiekfAcc::linearise(const Measurement& measurement, int k) {
  const int f = model_->dofCount();
  const auto& ind = model_->independentIndices();
  accelerations_->accelerations(state_.q, state_.qp, state_.t, qppModel_);
  if (k > 0) {
    derivatives_->compute(state_.q, state_.qp, state_.qpp, state_.t);
    sensors_->measure(state_.q, state_.qp, state_.qpp, predicted_);
    sensors_->jacobians(state_.q, state_.qp, state_.qpp, hq_, hqp_, hqpp_);
    derivatives_->independentJacobians(hq_, hqp_, hqpp_, hz_, hzp_, hzpp_);
    sensors_->innovation(measurement.values, predicted_, fullInnovation_);
    for (int j = 0; j < k; ++j) {
      const int c = channels_[static_cast<std::size_t>(j)];
      H_.row(j) << hz_.row(c), hzp_.row(c), hzpp_.row(c);
      v_[j] = fullInnovation_[c];
    }
  }
  // The virtual acceleration sensor: rows [0 0 I], residual z̈_model − z̈.
  H_.middleRows(k, f).setZero();
  H_.block(k, 2 * f, f, f).diagonal().setOnes();
  for (int i = 0; i < f; ++i) v_[k + i] = qppModel_[ind[static_cast<std::size_t>(i)]] - Xi_[2 * f + i];
  dX_ = Xm_ - Xi_;
  v_.head(k + f).noalias() -= H_.topRows(k + f) * dX_;
}

void DiekfAcc::recordPrior(int k) {
  applied_ = k;
  if (k == 0) {
    nis_ = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  priorInnovation_.head(k) = v_.head(k);  // X₀ = X⁻: the residual is y − h(X⁻)
  Eigen::Ref<Eigen::MatrixXd> Sy = Sy_.topLeftCorner(k, k);
  Sy = S_.topLeftCorner(k, k);
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(Sy);
  if (llt.info() != Eigen::Success) {
    nis_ = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  auto white = white_.head(k);
  white = priorInnovation_.head(k);
  llt.solveInPlace(white);
  nis_ = priorInnovation_.head(k).dot(white);
}

void DiekfAcc::step(const Measurement& measurement) {
  const int f = model_->dofCount();
  // 1. Prediction.
  Xm_.noalias() = F_ * X_;
  scratch_.noalias() = F_ * P_;
  Pm_.noalias() = scratch_ * F_.transpose();
  Pm_.diagonal() += Qd_;
  state_.t += dt_;
  const int k = finiteReadings(measurement, channels_.data(), health_);
  for (int j = 0; j < k; ++j) cov_[j] = variance_[channels_[static_cast<std::size_t>(j)]];
  applied_ = 0;
  nis_ = std::numeric_limits<double>::quiet_NaN();
  if (k == 0 && !options_.virtualSensorWithoutReadings) {
    X_ = Xm_;
    P_ = Pm_;
    completeState(X_);
    return;
  }
  // 2. Iterated EKF on [y; z̈_model].
  const int rows = k + f;
  auto H = H_.topRows(rows);
  auto HP = HP_.topRows(rows);
  auto Kt = Kt_.topRows(rows);
  Xi_ = Xm_;
  bool haveGain = false, converged = false;
  int iteration = 0;
  while (!converged && iteration < options_.maxIterations) {
    ++iteration;
    completeState(Xi_);
    linearise(measurement, k);
    HP.noalias() = H * Pm_;
    Eigen::Ref<Eigen::MatrixXd> S = S_.topLeftCorner(rows, rows);
    S.noalias() = HP * H.transpose();
    S.diagonal() += cov_.head(rows);
    if (iteration == 1) recordPrior(k);
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(S);
    if (llt.info() != Eigen::Success || !llt.matrixLLT().allFinite()) {
      ++health_.notPositiveDefinite;
      haveGain = false;
      break;
    }
    Kt = HP;
    llt.solveInPlace(Kt);
    dX_ = Xm_;
    dX_.noalias() += Kt.transpose() * v_.head(rows);
    dX_.swap(Xi_);  // Xi_ = the new iterate, dX_ = the previous one
    dX_ -= Xi_;
    converged = dX_.norm() <= options_.iterationTolerance;
    haveGain = true;
  }
  lastIterations_ = iteration;
  if (haveGain && !converged) ++health_.nonConvergedIterations;
  if (haveGain) {
    X_ = Xi_;
    P_ = Pm_;
    P_.noalias() -= Kt.transpose() * HP;
    symmetrize(P_);
    if (k > 0) ++health_.updates;
  } else {
    X_ = Xm_;
    P_ = Pm_;
  }
  // 3. The full state at X.
  completeState(X_);
  if (!isPositiveDefinite(P_, scratch_)) ++health_.notPositiveDefinite;
}

}  // namespace mbobs::filters

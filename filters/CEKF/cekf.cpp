#include "cekf.hpp"

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "cekf_parameters.hpp"
#include "mbobs/json_reader.hpp"
#include "positive_integer.hpp"

namespace mbobs::filters {

CekfOptions CekfOptions::read(const nlohmann::json& parameters, const std::string& location,
                              const NoiseParameters& noiseDefaults, const CekfOptions& defaults,
                              ParameterList declaration) {
  JsonReader reader(parameters, location);
  reader.declare(declaration);
  CekfOptions o = defaults;
  o.noise = NoiseParameters::read(reader, noiseDefaults);
  o.tolerance = reader.positiveNumber("tolerance", o.tolerance);
  o.maxIterations = positiveInteger(reader, "max_iterations", o.maxIterations);
  o.riccatiSubsteps = positiveInteger(reader, "riccati_substeps", o.riccatiSubsteps);
  o.exactCoupling = reader.boolean("f21_exact_coupling", o.exactCoupling);
  o.referenceInnovationSign = reader.boolean("reference_innovation_sign", o.referenceInnovationSign);
  reader.finish();
  return o;
}

ParameterList Cekf::declaredParameters() const { return kCekfParameters; }

nlohmann::json CekfOptions::resolved() const {
  nlohmann::json out = nlohmann::json::object();
  noise.writeTo(out);
  out["tolerance"] = tolerance;
  out["max_iterations"] = maxIterations;
  out["riccati_substeps"] = riccatiSubsteps;
  out["f21_exact_coupling"] = exactCoupling;
  out["reference_innovation_sign"] = referenceInnovationSign;
  return out;
}

void Cekf::initialize(const FilterSetup& setup) {
  refuseGates(setup);
  begin(setup);
  const auto options = CekfOptions::read(setup.parameters, parametersLocation(),
                                         NoiseParameters::defaultsFor(name(), *model_), defaultOptions(),
                                         declaredParameters());
  const auto& noise = options.noise;
  tolerance_ = options.tolerance;
  maxIterations_ = options.maxIterations;
  riccatiSubsteps_ = options.riccatiSubsteps;
  exactCoupling_ = options.exactCoupling;
  referenceInnovationSign_ = options.referenceInnovationSign;
  const int n = model_->coordinateCount();
  const int m = model_->constraintCount();
  const int f = model_->dofCount();
  const int p = sensors_->dimension();
  requireStdPerChannel(setup);
  for (int c = 0; c < p; ++c)
    if (!(setup.measurementStd[c] > 0.0) || !std::isfinite(setup.measurementStd[c]))
      throw InputError("filter '" + name() + "': the measurement standard deviation of channel " +
                       std::to_string(c) + " must be a positive number (Rn⁻¹ is used)");
  resolved_ = options.resolved();
  layout_ = dofStateLayout(f);

  driven_ = model_->hasDrivingConstraints();
  constantMass_ = model_->hasConstantMassMatrix();
  kin_ = std::make_unique<Kinematics>(*model_);
  deriv_ = std::make_unique<KinematicDerivatives>(*model_);
  reducedLu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(f);
  newtonLu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(2 * f);
  G_.assign(static_cast<std::size_t>(f), Eigen::MatrixXd::Zero(n, n));
  M_.resize(n, n);
  model_->massMatrix(state_.q, M_);
  Qc_ = Eigen::MatrixXd::Zero(2 * f, 2 * f);
  Qc_.diagonal().head(f).setConstant(noise.transitionNoiseZp);
  Qc_.diagonal().tail(f).setConstant(noise.transitionNoiseZpp);
  P_ = Eigen::MatrixXd::Zero(2 * f, 2 * f);
  P_.diagonal().head(f).setConstant(noise.initVarZ);
  P_.diagonal().tail(f).setConstant(noise.initVarZp);
  variance_ = setup.measurementStd.array().square();
  sizeWorkspace(n, m, f, p);
  available_ = 0;
  lastIterations_ = 0;
}

void Cekf::sizeWorkspace(int n, int m, int f, int p) {
  Kf_.resize(n, n);
  Cf_.resize(n, n);
  Rdot_.resize(n, f);
  A_.resize(n, f);
  MR_.resize(n, f);
  MRdot_.resize(n, f);
  Wz_.resize(n, f);
  Mbar_.resize(f, f);
  rhs_ff_.resize(f, f);
  sol_ff_.resize(f, f);
  F_ = Eigen::MatrixXd::Zero(2 * f, 2 * f);
  Pn_.resize(2 * f, 2 * f);
  Pdot_.resize(2 * f, 2 * f);
  FP_.resize(2 * f, 2 * f);
  hq_.resize(p, n);
  hqp_.resize(p, n);
  hqpp_.resize(p, n);
  hz_.resize(p, f);
  hzp_.resize(p, f);
  hzpp_.resize(p, f);
  Ha_.resize(p, 2 * f);
  HaP_.resize(p, 2 * f);
  Kt_.resize(p, 2 * f);
  K_.resize(2 * f, p);
  KH_.resize(2 * f, 2 * f);
  J_.resize(2 * f, 2 * f);
  predicted_.resize(p);
  fullInnovation_ = Eigen::VectorXd::Zero(p);
  nu_ = Eigen::VectorXd::Zero(p);
  X_.resize(2 * f);
  Xd_.resize(2 * f);
  Xn_.resize(2 * f);
  Xdn_.resize(2 * f);
  g_.resize(2 * f);
  dX_.resize(2 * f);
  w_2f_.resize(2 * f);
  qn_.resize(n);
  qpn_.resize(n);
  particular_n_.resize(n);
  qppPrev_.resize(n);
  zpp_.resize(f);
  c_.resize(m);
  Sc_.resize(n);
  Q_.resize(n);
  Qbar_.resize(f);
  w_n_.resize(n);
  u_n_.resize(n);
  v_n_.resize(n);
  w_f_.resize(f);
  channels_.resize(p);
}

Eigen::VectorXd Cekf::lastInnovation() const {
  if (referenceInnovationSign_) return nu_.head(available_);
  return -nu_.head(available_);
}

void Cekf::evaluateJacobian(const Eigen::VectorXd& q, const Eigen::VectorXd& qp,
                            const Eigen::VectorXd& qpp, double t) {
  const int f = model_->dofCount();
  deriv_->compute(q, qp, qpp, t);
  sensors_->jacobians(q, qp, qpp, hq_, hqp_, hqpp_);
  deriv_->independentJacobians(hq_, hqp_, hqpp_, hz_, hzp_, hzpp_);
  for (int j = 0; j < available_; ++j) {
    const int c = channels_[j];
    Ha_.row(j).head(f) = hz_.row(c);
    Ha_.row(j).tail(f) = hzp_.row(c);
  }
}

void Cekf::evaluateInnovation(const Eigen::VectorXd& q, const Eigen::VectorXd& qp,
                              const Eigen::VectorXd& qpp, const Measurement& measurement) {
  sensors_->measure(q, qp, qpp, predicted_);
  sensors_->innovation(predicted_, measurement.values, fullInnovation_);
  for (int j = 0; j < available_; ++j) {
    const int c = channels_[j];
    nu_[j] = fullInnovation_[c];  // predicted minus measured (as mbeEstimatorCEKF)
  }
}

void Cekf::linearise(const Eigen::VectorXd& q, const Eigen::VectorXd& qp, double t) {
  const int f = model_->dofCount();
  const auto& R = deriv_->R();  // at q
  if (!constantMass_) model_->massMatrix(q, M_);
  for (int i = 0; i < f; ++i) {
    auto& G = G_[static_cast<std::size_t>(i)];
    deriv_->rColumnJacobian(i, G);
    Rdot_.col(i).noalias() = G * qp;
  }
  MR_.noalias() = M_ * R;
  Mbar_.noalias() = R.transpose() * MR_;
  reducedLu_.compute(Mbar_);
  if (!exactCoupling_) {
    // Reference: A(:,i) = M G_i R(:,i) z̈_i, F21 = −M̄⁻¹ Rᵀ (2A).
    for (int i = 0; i < f; ++i) {
      w_n_.noalias() = G_[static_cast<std::size_t>(i)] * R.col(i);
      A_.col(i).noalias() = M_ * w_n_;
      A_.col(i) *= 2.0 * zpp_[i];
    }
    rhs_ff_.noalias() = R.transpose() * A_;
  } else {
    // (∂M̄/∂z_j) z̈ = R_{z,j}ᵀ (M R z̈) + Rᵀ M (R_{z,j} z̈), R_{z,j}(:,i) = G_i R(:,j).
    u_n_.noalias() = MR_ * zpp_;
    for (int j = 0; j < f; ++j) {
      for (int i = 0; i < f; ++i) Wz_.col(i).noalias() = G_[static_cast<std::size_t>(i)] * R.col(j);
      v_n_.noalias() = Wz_ * zpp_;
      w_n_.noalias() = M_ * v_n_;
      rhs_ff_.col(j).noalias() = Wz_.transpose() * u_n_;
      rhs_ff_.col(j).noalias() += R.transpose() * w_n_;
    }
  }
  sol_ff_.noalias() = reducedLu_.solve(rhs_ff_);
  F_.setZero();
  F_.topRightCorner(f, f).diagonal().setOnes();
  F_.bottomLeftCorner(f, f) = -sol_ff_;
  // F22 = −M̄⁻¹ Rᵀ (M Ṙ + C R), C = −∂Q/∂q̇ at the previous estimate.
  model_->forceJacobians(q, qp, t, Kf_, Cf_);
  MRdot_.noalias() = M_ * Rdot_;
  MRdot_.noalias() += Cf_ * R;
  rhs_ff_.noalias() = R.transpose() * MRdot_;
  sol_ff_.noalias() = reducedLu_.solve(rhs_ff_);
  F_.bottomRightCorner(f, f) = -sol_ff_;
}

const Eigen::MatrixXd& Cekf::newtonSensorJacobian(bool current) {
  if (!current) evaluateJacobian(qn_, qpn_, qppPrev_, kin_->time());
  return Ha_;
}

void Cekf::matrixRVelocity(ConstVectorRef zp, Eigen::VectorXd& qp) {
  qp.noalias() = kin_->R() * zp;
  if (!driven_) return;
  kin_->applyS(kin_->drivingRate(), particular_n_);  // Φq q̇ = ḃ: the particular part S ḃ
  qp += particular_n_;
}

void Cekf::reducedDynamics(const Eigen::VectorXd& qp) {
  const auto& R = kin_->R();
  if (!constantMass_) model_->massMatrix(kin_->configuration(), M_);
  MR_.noalias() = M_ * R;
  Mbar_.noalias() = R.transpose() * MR_;
  reducedLu_.compute(Mbar_);
  // Sc = accel_problem(q, q̇, 0), c = −Φ̇q q̇ (+ b̈ for driving constraints).
  model_->constraintJacobianDotTimesVelocity(kin_->configuration(), qp, c_);
  c_ = -c_;
  if (driven_) c_ += kin_->drivingAcceleration();
  kin_->applyS(c_, Sc_);
  w_n_ = Q_;
  w_n_.noalias() -= M_ * Sc_;
  Qbar_.noalias() = R.transpose() * w_n_;
}

double Cekf::residual() {
  const int f = model_->dofCount();
  g_.head(f) = Xdn_.head(f) - Xn_.tail(f);
  g_.tail(f).noalias() = Mbar_ * Xdn_.tail(f);
  g_.tail(f) -= Qbar_;
  if (available_ > 0) {
    w_2f_.noalias() = K_.leftCols(available_) * nu_.head(available_);
    g_.head(f) += w_2f_.head(f);
    w_f_.noalias() = Mbar_ * w_2f_.tail(f);
    g_.tail(f) += w_f_;
  }
  return g_.norm();
}

void Cekf::step(const Measurement& measurement) {
  const int k = available_ = finiteReadings(measurement, channels_.data(), health_);
  qppPrev_ = state_.qpp;
  loadPreviousEstimate();
  // 1. Linearisation at the previous estimate (H there only if readings are applied).
  if (k > 0)
    evaluateJacobian(state_.q, state_.qp, state_.qpp, state_.t);
  else
    deriv_->kinematics().setConfiguration(state_.q);
  linearise(state_.q, state_.qp, state_.t);
  integrateRiccati(k);
  const double tNext = state_.t + dt_;
  predict(tNext);
  if (k > 0) fixGain(k, measurement, tNext);
  solveTrapezoidal(k, measurement, tNext, k > 0);  // with readings, Ha_ holds H at the predictor
  writeEstimate(tNext);
}

void Cekf::loadPreviousEstimate() {
  const int f = model_->dofCount();
  const auto& ind = model_->independentIndices();
  // Explicit loops: indexing with the std::vector of DOF indices would copy it (allocate).
  for (int i = 0; i < f; ++i) {
    const int c = ind[static_cast<std::size_t>(i)];
    zpp_[i] = state_.qpp[c];
    X_[i] = state_.q[c];
    X_[f + i] = state_.qp[c];
    Xd_[i] = state_.qp[c];
    Xd_[f + i] = zpp_[i];
  }
}

void Cekf::integrateRiccati(int k) {
  // 2. Riccati equation, explicit Euler (riccati_substeps = 1: the reference).
  Pn_ = P_;
  const double h = dt_ / riccatiSubsteps_;
  for (int s = 0; s < riccatiSubsteps_; ++s) {
    FP_.noalias() = F_ * Pn_;
    Pdot_ = FP_ + FP_.transpose();
    Pdot_ += Qc_;
    if (k > 0) {
      auto HP = HaP_.topRows(k);
      auto WHP = Kt_.topRows(k);
      HP.noalias() = Ha_.topRows(k) * Pn_;
      for (int j = 0; j < k; ++j) WHP.row(j) = HP.row(j) / variance_[channels_[j]];
      Pdot_.noalias() -= HP.transpose() * WHP;
    }
    Pn_ += h * Pdot_;
    symmetrize(Pn_);
  }
}

void Cekf::predict(double tNext) {
  // 3. Predictor: explicit Euler on X, then the bare model's accelerations.
  const int f = model_->dofCount();
  const auto& ind = model_->independentIndices();
  Xn_ = X_ + dt_ * Xd_;
  Xdn_ = Xd_;
  qn_ = state_.q;
  for (int i = 0; i < f; ++i) qn_[ind[static_cast<std::size_t>(i)]] = Xn_[i];
  kin_->setTime(tNext);  // the problems of this step: Φ(q) = b(t⁺), Φq q̇ = ḃ(t⁺), Φq q̈ = b̈(t⁺) − Φ̇q q̇
  if (!kin_->solvePosition(qn_).converged) ++health_.nonConvergedIterations;
  matrixRVelocity(Xn_.tail(f), qpn_);
  model_->forces(qn_, qpn_, tNext, Q_);  // kept for the whole step (as mbeEstimatorCEKF)
  reducedDynamics(qpn_);
  w_f_.noalias() = reducedLu_.solve(Qbar_);
  Xdn_.tail(f) = w_f_;
}

void Cekf::fixGain(int k, const Measurement& measurement, double tNext) {
  // 4. Continuous-time gain K = P⁺ Hᵀ Rn⁻¹, fixed for the step; ν = ŷ − y.
  evaluateJacobian(qn_, qpn_, qppPrev_, tNext);
  auto K = K_.leftCols(k);
  K.noalias() = Pn_ * Ha_.topRows(k).transpose();
  for (int j = 0; j < k; ++j) K.col(j) /= variance_[channels_[j]];
  evaluateInnovation(qn_, qpn_, qppPrev_, measurement);
  ++health_.updates;
}

void Cekf::solveTrapezoidal(int k, const Measurement& measurement, double tNext, bool jacobianCurrent) {
  // 5.–6. Newton iterations on the trapezoidal residual.
  const int f = model_->dofCount();
  const auto& ind = model_->independentIndices();
  double error = residual();
  int iterations = 0;
  const double twoOverDt = 2.0 / dt_;
  while (error > tolerance_ && iterations < maxIterations_) {
    ++iterations;
    refreshNewton(iterations, k, tNext);
    assembleNewtonMatrix(k, jacobianCurrent);
    newtonLu_.compute(J_);
    dX_.noalias() = newtonLu_.solve(g_);
    Xn_ -= dX_;
    Xdn_ = twoOverDt * (Xn_ - X_) - Xd_;
    for (int i = 0; i < f; ++i) qn_[ind[static_cast<std::size_t>(i)]] = Xn_[i];
    if (!kin_->solvePosition(qn_).converged) ++health_.nonConvergedIterations;
    reducedDynamics(qpn_);  // Sc with the previous iterate's q̇, Q unchanged (as mbeEstimatorCEKF)
    matrixRVelocity(Xn_.tail(f), qpn_);
    jacobianCurrent = false;
    if (k > 0) evaluateInnovation(qn_, qpn_, qppPrev_, measurement);
    error = residual();
  }
  lastIterations_ = iterations;
  if (error > tolerance_) ++health_.nonConvergedIterations;
}

void Cekf::assembleNewtonMatrix(int k, bool jacobianCurrent) {
  const int f = model_->dofCount();
  const double twoOverDt = 2.0 / dt_;
  for (int i = 0; i < f; ++i) Rdot_.col(i).noalias() = G_[static_cast<std::size_t>(i)] * qpn_;
  J_.setZero();
  J_.topLeftCorner(f, f).diagonal().setConstant(twoOverDt);
  J_.topRightCorner(f, f).diagonal().setConstant(-1.0);
  MRdot_.noalias() = M_ * Rdot_;
  J_.bottomRightCorner(f, f).noalias() = kin_->R().transpose() * MRdot_;
  J_.bottomRightCorner(f, f) += twoOverDt * Mbar_;
  if (k > 0) {
    KH_.noalias() = K_.leftCols(k) * newtonSensorJacobian(jacobianCurrent).topRows(k);
    J_.topRows(f) += KH_.topRows(f);
    J_.bottomRows(f).noalias() += Mbar_ * KH_.bottomRows(f);
  }
}

void Cekf::writeEstimate(double tNext) {
  // 7. Output: the model's z̈ (without the Kalman term) and the kinematic problems.
  const int f = model_->dofCount();
  w_f_.noalias() = reducedLu_.solve(Qbar_);
  P_ = Pn_;
  state_.q = qn_;
  if (!kin_->solvePosition(state_.q).converged) ++health_.nonConvergedIterations;
  kin_->solveVelocity(Xn_.tail(f), state_.qp);
  kin_->solveAcceleration(qpn_, w_f_, state_.qpp);
  state_.t = tNext;
  if (!isPositiveDefinite(P_, FP_)) ++health_.notPositiveDefinite;
}

}  // namespace mbobs::filters

#include "ukf.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "choice.hpp"
#include "mbobs/json_reader.hpp"
#include "ukf_parameters.hpp"

namespace mbobs::filters {
namespace {
// Element loops instead of q(indices) views: an Eigen view indexed by a std::vector copies the
// vector, which would allocate at every step.
void setIndependent(VectorRef q, const std::vector<int>& ind, ConstVectorRef z) {
  for (std::size_t i = 0; i < ind.size(); ++i) q[ind[i]] = z[static_cast<Eigen::Index>(i)];
}
/// out = [z; ż] of a full state.
void independentState(const State& s, const std::vector<int>& ind, VectorRef out) {
  const auto f = static_cast<Eigen::Index>(ind.size());
  for (Eigen::Index i = 0; i < f; ++i) {
    out[i] = s.q[ind[static_cast<std::size_t>(i)]];
    out[f + i] = s.qp[ind[static_cast<std::size_t>(i)]];
  }
}
}  // namespace

UnscentedWeights unscentedWeights(int dimension, double alpha, double beta, double kappa) {
  const double L = static_cast<double>(dimension);
  const double c = alpha * alpha * (L + kappa);  // L + λ, without the cancellation of λ + L
  UnscentedWeights w;
  w.lambda = c - L;
  w.gamma = std::sqrt(c);
  w.mean0 = w.lambda / c;
  w.covariance0 = w.mean0 + (1.0 - alpha * alpha + beta);
  w.others = 1.0 / (2.0 * c);
  return w;
}

namespace {
const Names<UkfOptions::Integrator> kIntegrators{{"trapezoidal", UkfOptions::Integrator::trapezoidal},
                                                 {"euler", UkfOptions::Integrator::euler},
                                                 {"ali3p", UkfOptions::Integrator::ali3p}};
}  // namespace

UkfOptions UkfOptions::read(const nlohmann::json& parameters, const std::string& location,
                            const NoiseParameters& noiseDefaults, int dofs) {
  JsonReader reader(parameters, location);
  reader.declare(kUkfParameters);
  UkfOptions o;
  o.noise = NoiseParameters::read(reader, noiseDefaults, NoiseParameters::dofStateKeys());
  o.alpha = reader.positiveNumber("alpha", o.alpha);
  o.beta = reader.number("beta", o.beta);
  o.kappa = reader.number("kappa", o.kappa);
  const std::string integrator = reader.string("integrator", "trapezoidal");
  o.baumgarte.epsilon = reader.nonNegativeNumber("baumgarte_epsilon", o.baumgarte.epsilon);
  o.baumgarte.omega = reader.nonNegativeNumber("baumgarte_omega", o.baumgarte.omega);
  o.trapezoidal.tolerance = reader.positiveNumber("trapezoidal_tolerance", o.trapezoidal.tolerance);
  o.trapezoidal.maxIterations = reader.integer("trapezoidal_max_iterations", o.trapezoidal.maxIterations);
  o.minEigenvalue = reader.nonNegativeNumber("min_eigenvalue", o.minEigenvalue);
  const bool penaltyGiven = reader.has("penalty");
  o.penalty = reader.positiveNumber("penalty", o.penalty);
  reader.finish();
  o.integrator = chosen(reader, "integrator", integrator, kIntegrators);
  if (penaltyGiven && o.integrator != Integrator::ali3p)
    throw InputError(reader.locationOf("penalty") + ": expected no penalty with \"integrator\": \"" + integrator +
                     "\" (the penalty α is ALI3-P's), got one");
  if (o.trapezoidal.maxIterations < 1)
    throw InputError(reader.locationOf("trapezoidal_max_iterations") + ": expected at least 1, got " +
                     std::to_string(o.trapezoidal.maxIterations));
  const int L = 2 * dofs;
  if (!(o.alpha * o.alpha * (L + o.kappa) > 0.0))
    throw InputError(reader.locationOf("kappa") + ": alpha²·(L + kappa) must be positive (L = " +
                     std::to_string(L) + "), got kappa = " + std::to_string(o.kappa));
  return o;
}

nlohmann::json UkfOptions::resolved() const {
  nlohmann::json out = nlohmann::json::object();
  noise.writeTo(out);
  out["alpha"] = alpha;
  out["beta"] = beta;
  out["kappa"] = kappa;
  out["integrator"] = nameOf(integrator, kIntegrators);
  if (integrator == Integrator::ali3p) out["penalty"] = penalty;
  out["baumgarte_epsilon"] = baumgarte.epsilon;
  out["baumgarte_omega"] = baumgarte.omega;
  out["trapezoidal_tolerance"] = trapezoidal.tolerance;
  out["trapezoidal_max_iterations"] = trapezoidal.maxIterations;
  out["min_eigenvalue"] = minEigenvalue;
  return out;
}

void Ukf::initialize(const FilterSetup& setup) {
  refuseGates(setup);
  begin(setup);
  const int n = model_->coordinateCount();
  const int f = model_->dofCount();
  const int L = 2 * f;
  const int p = sensors_->dimension();
  const auto options =
      UkfOptions::read(setup.parameters, parametersLocation(), NoiseParameters::defaultsFor(name(), *model_), f);
  const auto& noise = options.noise;
  requireStdPerChannel(setup);
  resolved_ = options.resolved();
  minEigenvalue_ = options.minEigenvalue;

  weights_ = unscentedWeights(L, options.alpha, options.beta, options.kappa);
  const int points = 2 * L + 1;
  wm_ = Eigen::VectorXd::Constant(points, weights_.others);
  wc_ = wm_;
  wm_[0] = weights_.mean0;
  wc_[0] = weights_.covariance0;
  layout_ = dofStateLayout(f);

  resetPerPoint_ = options.integrator == UkfOptions::Integrator::ali3p;
  if (resetPerPoint_) {
    // Each point starts from its own consistent q̈ and zero multipliers: ALI3-P's state between
    // steps (λ, the previous acceleration) belongs to one trajectory, not to 2L + 1 of them.
    Ali3pOptions ali3p;
    ali3p.penalty = options.penalty;
    ali3p.startFromGivenAcceleration = true;
    stepper_ = makeAli3p(*model_, ali3p);
  } else {
    auto solver = makeLagrangeBaumgarte(*model_, options.baumgarte);
    stepper_ = options.integrator == UkfOptions::Integrator::euler
                   ? makeForwardEuler(std::move(solver))
                   : makeTrapezoidal(std::move(solver), options.trapezoidal);
  }
  stepper_->reset();
  kinematics_ = std::make_unique<Kinematics>(*model_);
  points_.assign(static_cast<std::size_t>(points), State(n));

  P_ = Eigen::MatrixXd::Zero(L, L);
  const auto perDof = noise.dofState(*model_);
  P_.diagonal().head(f) = perDof.initVarZ;
  P_.diagonal().tail(f) = perDof.initVarZp;
  Qd_ = vanLoanPlantNoise(perDof.qa, perDof.qb, dt_);
  chol_.resize(L, L);
  scratch_.resize(L, L);
  sigma_.resize(L, points);
  propagated_.resize(L, points);
  dev_.resize(L, points);
  weighted_.resize(L, points);
  measured_.resize(p, points);
  measuredDev_.resize(p, points);
  dY_.resize(p, points);
  dYw_.resize(p, points);
  Pyy_.resize(p, p);
  Pxy_.resize(L, p);
  Kt_.resize(p, L);
  x_.resize(L);
  meanY_.resize(p);
  fullInnovation_ = Eigen::VectorXd::Zero(p);
  whitened_.resize(p);
  nu_.resize(p);
  rn_.resize(p);
  dx_.resize(L);
  variance_ = setup.measurementStd.array().square();
  applied_ = 0;
  lastCheckFailed_ = false;
}

void Ukf::throwNotPositiveDefinite() {
  if (!lastCheckFailed_) ++health_.notPositiveDefinite;
  // Off the hot path: the run stops here, so allocating is fine.
  std::ostringstream message;
  message << "UKF: the covariance is not positive definite at t = " << state_.t << " s";
  if (P_.allFinite()) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(P_, Eigen::EigenvaluesOnly);
    message << " (smallest eigenvalue " << eigen.eigenvalues().minCoeff() << ")";
  } else {
    message << " (non-finite entries)";
  }
  message << "; the sigma points need every eigenvalue > min_eigenvalue = " << minEigenvalue_
          << " (the toolbox's mbeEstimatorUKF aborts here, toolbox behaviour #30)";
  throw NumericalError(message.str());
}

void Ukf::drawSigmaPoints() {
  const int f = model_->dofCount();
  const int L = 2 * f;
  const auto& ind = model_->independentIndices();
  // Every eigenvalue of P above the threshold ⇔ P − threshold·I passes a Cholesky test.
  chol_ = P_;
  chol_.diagonal().array() -= minEigenvalue_;
  {
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> test(chol_);
    if (test.info() != Eigen::Success || !P_.allFinite()) throwNotPositiveDefinite();
  }
  chol_ = P_;
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(chol_);
  if (llt.info() != Eigen::Success) throwNotPositiveDefinite();
  chol_.triangularView<Eigen::StrictlyUpper>().setZero();  // chol_ = S, P = S Sᵀ
  independentState(state_, ind, x_);
  sigma_.col(0) = x_;
  for (int i = 0; i < L; ++i) {
    sigma_.col(2 * i + 1) = x_ + weights_.gamma * chol_.col(i);
    sigma_.col(2 * i + 2) = x_ - weights_.gamma * chol_.col(i);
  }
}

void Ukf::propagateSigmaPoints() {
  const int f = model_->dofCount();
  const auto& ind = model_->independentIndices();
  kinematics_->setTime(state_.t);  // the sigma points live at t (driving constraints Φ(q) = b(t))
  for (Eigen::Index j = 0; j < sigma_.cols(); ++j) {
    State& s = points_[static_cast<std::size_t>(j)];
    s.q = state_.q;  // the position problem starts from the filter's current q
    setIndependent(s.q, ind, sigma_.col(j).head(f));
    const auto position = kinematics_->solvePosition(s.q);
    if (!position.converged) ++health_.nonConvergedIterations;
    kinematics_->solveVelocity(sigma_.col(j).tail(f), s.qp);
    s.t = state_.t;
    stepper_->accelerations(s.q, s.qp, s.t, s.qpp);
    if (resetPerPoint_) stepper_->reset();
    const auto report = stepper_->step(s, dt_);
    if (!report.converged) ++health_.nonConvergedIterations;
    independentState(s, ind, propagated_.col(j));
  }
  // X⁻ = X₀ + Σ w_m (X_j − X₀); P⁻ = Σ w_c (X_j − X⁻)(X_j − X⁻)ᵀ + Q_d.
  dev_ = propagated_.colwise() - propagated_.col(0);
  x_.noalias() = dev_ * wm_;
  x_ += propagated_.col(0);
  dev_ = propagated_.colwise() - x_;
  weighted_.noalias() = dev_ * wc_.asDiagonal();
  P_.noalias() = weighted_ * dev_.transpose();
  P_ += Qd_;
  symmetrize(P_);
}

void Ukf::update(const Measurement& measurement) {
  const Eigen::Index p = sensors_->dimension();
  for (Eigen::Index j = 0; j < measured_.cols(); ++j) {
    const State& s = points_[static_cast<std::size_t>(j)];
    sensors_->measure(s.q, s.qp, s.qpp, measured_.col(j));
  }
  // Deviations through the sensors' own innovation, so that angle channels (a GPS course) are
  // averaged and differenced on the circle, not across the ±π cut.
  for (Eigen::Index j = 0; j < measured_.cols(); ++j)
    sensors_->innovation(measured_.col(j), measured_.col(0), measuredDev_.col(j));
  meanY_.noalias() = measuredDev_ * wm_;
  meanY_ += measured_.col(0);
  for (Eigen::Index j = 0; j < measured_.cols(); ++j)
    sensors_->innovation(measured_.col(j), meanY_, measuredDev_.col(j));
  sensors_->innovation(measurement.values, meanY_, fullInnovation_);
  // Gather the channels with a finite reading.
  Eigen::Index k = 0;
  for (Eigen::Index c = 0; c < p; ++c) {
    if (!measurement.available[c]) continue;
    const double nu = fullInnovation_[c];
    if (!std::isfinite(nu)) {
      ++health_.skippedNonFinite;
      continue;
    }
    dY_.row(k) = measuredDev_.row(c);
    nu_[k] = nu;
    rn_[k] = variance_[c];
    ++k;
  }
  if (k == 0) return;
  auto dY = dY_.topRows(k);
  auto dYw = dYw_.topRows(k);
  dYw.noalias() = dY * wc_.asDiagonal();
  Eigen::Ref<Eigen::MatrixXd> Pyy = Pyy_.topLeftCorner(k, k);
  Pyy.noalias() = dYw * dY.transpose();
  Pyy.diagonal() += rn_.head(k);
  auto Pxy = Pxy_.leftCols(k);
  Pxy.noalias() = weighted_ * dY.transpose();
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(Pyy);
  if (llt.info() != Eigen::Success || !llt.matrixLLT().allFinite()) {  // (LLT passes a NaN)
    ++health_.notPositiveDefinite;
    return;
  }
  // νᵀ P_yy⁻¹ ν = |L⁻¹ ν|² with P_yy = L Lᵀ.
  auto whitened = whitened_.head(k);
  whitened = nu_.head(k);
  llt.matrixL().solveInPlace(whitened);
  nis_ = whitened.squaredNorm();
  // Kᵀ = P_yy⁻¹ P_xyᵀ; X⁺ = X⁻ + K ν; P⁺ = P⁻ − K P_yy Kᵀ = P⁻ − P_xy Kᵀ.
  Eigen::Ref<Eigen::MatrixXd> Kt = Kt_.topRows(k);
  Kt = Pxy.transpose();
  llt.solveInPlace(Kt);
  dx_.noalias() = Kt.transpose() * nu_.head(k);
  x_ += dx_;
  P_.noalias() -= Pxy * Kt;
  symmetrize(P_);
  applied_ = k;
  ++health_.updates;
}

void Ukf::step(const Measurement& measurement) {
  const int f = model_->dofCount();
  const auto& ind = model_->independentIndices();
  applied_ = 0;
  nis_ = std::numeric_limits<double>::quiet_NaN();
  drawSigmaPoints();
  propagateSigmaPoints();
  if (measurement.any()) update(measurement);
  lastCheckFailed_ = !isPositiveDefinite(P_, scratch_);
  if (lastCheckFailed_) ++health_.notPositiveDefinite;
  // The filter's full state at X⁺, from the propagated central point.
  state_.t += dt_;
  state_.q = points_[0].q;
  setIndependent(state_.q, ind, x_.head(f));
  kinematics_->setTime(state_.t);
  const auto position = kinematics_->solvePosition(state_.q);
  if (!position.converged) ++health_.nonConvergedIterations;
  kinematics_->solveVelocity(x_.tail(f), state_.qp);
  stepper_->accelerations(state_.q, state_.qp, state_.t, state_.qpp);
}

}  // namespace mbobs::filters

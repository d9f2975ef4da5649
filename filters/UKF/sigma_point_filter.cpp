#include "sigma_point_filter.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "choice.hpp"
#include "dof_names.hpp"
#include "point_pool.hpp"

namespace mbobs::filters {
namespace {
const Names<SigmaPointOptions::Integrator> kIntegrators{{"trapezoidal", SigmaPointOptions::Integrator::trapezoidal},
                                                        {"euler", SigmaPointOptions::Integrator::euler},
                                                        {"ali3p", SigmaPointOptions::Integrator::ali3p}};
}  // namespace

SigmaPointOptions SigmaPointOptions::read(JsonReader& reader, const NoiseParameters& noiseDefaults) {
  SigmaPointOptions o;
  o.noise = NoiseParameters::read(reader, noiseDefaults, NoiseParameters::dofStateKeys());
  o.integratorName_ = reader.string("integrator", "trapezoidal");
  o.baumgarte.epsilon = reader.nonNegativeNumber("baumgarte_epsilon", o.baumgarte.epsilon);
  o.baumgarte.omega = reader.nonNegativeNumber("baumgarte_omega", o.baumgarte.omega);
  o.trapezoidal.tolerance = reader.positiveNumber("trapezoidal_tolerance", o.trapezoidal.tolerance);
  o.trapezoidal.maxIterations = reader.integer("trapezoidal_max_iterations", o.trapezoidal.maxIterations);
  o.minEigenvalue = reader.nonNegativeNumber("min_eigenvalue", o.minEigenvalue);
  o.excludedNames = dofNameList(reader, "excluded_dofs");
  o.excludedLocation_ = reader.locationOf("excluded_dofs");
  o.penaltyGiven_ = reader.has("penalty");
  o.penalty = reader.positiveNumber("penalty", o.penalty);
  return o;
}

void SigmaPointOptions::check(const JsonReader& reader) {
  integrator = chosen(reader, "integrator", integratorName_, kIntegrators);
  if (penaltyGiven_ && integrator != Integrator::ali3p)
    throw InputError(reader.locationOf("penalty") + ": expected no penalty with \"integrator\": \"" +
                     integratorName_ + "\" (the penalty α is ALI3-P's), got one");
  if (trapezoidal.maxIterations < 1)
    throw InputError(reader.locationOf("trapezoidal_max_iterations") + ": expected at least 1, got " +
                     std::to_string(trapezoidal.maxIterations));
}

void SigmaPointOptions::writeTo(nlohmann::json& out) const {
  noise.writeTo(out);
  out["integrator"] = nameOf(integrator, kIntegrators);
  if (integrator == Integrator::ali3p) out["penalty"] = penalty;
  out["baumgarte_epsilon"] = baumgarte.epsilon;
  out["baumgarte_omega"] = baumgarte.omega;
  out["trapezoidal_tolerance"] = trapezoidal.tolerance;
  out["trapezoidal_max_iterations"] = trapezoidal.maxIterations;
  out["min_eigenvalue"] = minEigenvalue;
  if (!excludedNames.empty()) out["excluded_dofs"] = excludedNames;
}

std::vector<int> SigmaPointOptions::estimatedDofs(const Model& model) const {
  return filters::estimatedDofs(excludedLocation_, model, excludedNames);
}

// Element loops instead of q(indices) views: an Eigen view indexed by a std::vector copies the
// vector, which would allocate at every step.
void SigmaPointFilter::stateOf(const State& s, VectorRef out) const {
  const auto fs = static_cast<Eigen::Index>(coordinates_.size());
  for (Eigen::Index k = 0; k < fs; ++k) {
    out[k] = s.q[coordinates_[static_cast<std::size_t>(k)]];
    out[fs + k] = s.qp[coordinates_[static_cast<std::size_t>(k)]];
  }
}

void SigmaPointFilter::setPositions(VectorRef q, ConstVectorRef z) const {
  for (std::size_t k = 0; k < coordinates_.size(); ++k) q[coordinates_[k]] = z[static_cast<Eigen::Index>(k)];
}

void SigmaPointFilter::fullVelocity(ConstVectorRef zp, ConstVectorRef others, VectorRef out) const {
  const auto& ind = model_->independentIndices();
  for (std::size_t i = 0; i < ind.size(); ++i) out[static_cast<Eigen::Index>(i)] = others[ind[i]];
  for (std::size_t k = 0; k < estimatedPositions_.size(); ++k)
    out[estimatedPositions_[k]] = zp[static_cast<Eigen::Index>(k)];
}

SigmaPointFilter::SigmaPointFilter() = default;
SigmaPointFilter::~SigmaPointFilter() = default;

SigmaPointFilter::Workspace SigmaPointFilter::makeWorkspace(const SigmaPointOptions& options) const {
  Workspace w;
  if (options.integrator == SigmaPointOptions::Integrator::ali3p) {
    // Each point starts from its own consistent q̈ and zero multipliers: ALI3-P's state between
    // steps (λ, the previous acceleration) belongs to one trajectory, not to every point's.
    Ali3pOptions ali3p;
    ali3p.penalty = options.penalty;
    ali3p.startFromGivenAcceleration = true;
    w.stepper = makeAli3p(*model_, ali3p);
  } else {
    auto solver = makeLagrangeBaumgarte(*model_, options.baumgarte);
    w.stepper = options.integrator == SigmaPointOptions::Integrator::euler
                    ? makeForwardEuler(std::move(solver))
                    : makeTrapezoidal(std::move(solver), options.trapezoidal);
  }
  w.stepper->reset();
  w.kinematics = std::make_unique<Kinematics>(*model_);
  return w;
}

void SigmaPointFilter::chooseDofs(const SigmaPointOptions& options) {
  const int f = model_->dofCount();
  estimatedPositions_ = options.estimatedDofs(*model_);
  coordinates_.clear();
  for (const int dof : estimatedPositions_)
    coordinates_.push_back(model_->independentIndices()[static_cast<std::size_t>(dof)]);
  const auto fs = static_cast<int>(estimatedPositions_.size());
  layout_ = dofStateLayout(f);
  layout_.position.assign(static_cast<std::size_t>(f), -1);
  layout_.velocity.assign(static_cast<std::size_t>(f), -1);
  for (int k = 0; k < fs; ++k) {
    layout_.position[static_cast<std::size_t>(estimatedPositions_[static_cast<std::size_t>(k)])] = k;
    layout_.velocity[static_cast<std::size_t>(estimatedPositions_[static_cast<std::size_t>(k)])] = fs + k;
  }
}

void SigmaPointFilter::initialCovariance(const SigmaPointOptions& options) {
  const auto fs = static_cast<int>(estimatedPositions_.size());
  P_ = Eigen::MatrixXd::Zero(2 * fs, 2 * fs);
  const auto perDof = options.noise.dofState(*model_);
  Eigen::VectorXd qa(fs), qb(fs);
  for (int k = 0; k < fs; ++k) {
    const auto dof = estimatedPositions_[static_cast<std::size_t>(k)];
    P_(k, k) = perDof.initVarZ[dof];
    P_(fs + k, fs + k) = perDof.initVarZp[dof];
    qa[k] = perDof.qa[dof];
    qb[k] = perDof.qb[dof];
  }
  Qd_ = vanLoanPlantNoise(qa, qb, dt_);
}

void SigmaPointFilter::initialize(const FilterSetup& setup) {
  refuseGates(setup);
  begin(setup);
  const int n = model_->coordinateCount();
  auto configuration = configure(setup);
  const auto& options = configuration.options;
  requireStdPerChannel(setup);
  resolved_ = configuration.resolved;
  minEigenvalue_ = options.minEigenvalue;
  chooseDofs(options);
  initialCovariance(options);
  set_ = std::move(configuration.set);
  const Eigen::Index points = set_->count();
  wm_ = set_->meanWeights();
  wc_ = set_->covarianceWeights();

  resetPerPoint_ = options.integrator == SigmaPointOptions::Integrator::ali3p;
  workspaces_.clear();
  const Eigen::Index spaces = configuration.workspacePerPoint ? points : 1;
  for (Eigen::Index j = 0; j < spaces; ++j) workspaces_.push_back(makeWorkspace(options));
  pool_ = configuration.workspacePerPoint && configuration.threads > 1
              ? std::make_unique<PointPool>(configuration.threads)
              : nullptr;
  points_.assign(static_cast<std::size_t>(points), State(n));
  limitsHit_.assign(static_cast<std::size_t>(points), 0);
  // The initial estimate's acceleration is taken as the one its trajectory carries.
  carriedShift_ = Eigen::VectorXd::Zero(n);
  if (resetPerPoint_) {
    Eigen::VectorXd consistent(n);
    workspaces_[0].stepper->accelerations(state_.q, state_.qp, state_.t, consistent);
    carriedShift_ = state_.qpp - consistent;
  }
  sizeWorkspaces(points, setup.measurementStd);
}

void SigmaPointFilter::sizeWorkspaces(Eigen::Index points, const Eigen::VectorXd& measurementStd) {
  const Eigen::Index L = P_.rows();
  const Eigen::Index p = sensors_->dimension();
  pointVelocities_.resize(model_->dofCount(), points);
  velocity_.resize(model_->dofCount());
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
  variance_ = measurementStd.array().square();
  applied_ = 0;
  lastCheckFailed_ = false;
}

void SigmaPointFilter::throwNotPositiveDefinite() {
  if (!lastCheckFailed_) ++health_.notPositiveDefinite;
  // Off the hot path: the run stops here, so allocating is fine.
  std::ostringstream message;
  message << name() << ": the covariance is not positive definite at t = " << state_.t << " s";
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

void SigmaPointFilter::drawSigmaPoints() {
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
  stateOf(state_, x_);
  set_->draw(x_, chol_, sigma_);
}

int SigmaPointFilter::propagatePoint(Eigen::Index j) {
  const auto fs = static_cast<Eigen::Index>(coordinates_.size());
  auto& workspace = workspaceOf(j);
  State& s = points_[static_cast<std::size_t>(j)];
  int limits = 0;
  workspace.kinematics->setTime(state_.t);  // the sigma points live at t (driving constraints Φ(q) = b(t))
  s.q = state_.q;  // the position problem starts from the filter's current q
  setPositions(s.q, sigma_.col(j).head(fs));
  if (!workspace.kinematics->solvePosition(s.q).converged) ++limits;
  fullVelocity(sigma_.col(j).tail(fs), state_.qp, pointVelocities_.col(j));
  workspace.kinematics->solveVelocity(pointVelocities_.col(j), s.qp);
  s.t = state_.t;
  workspace.stepper->accelerations(s.q, s.qp, s.t, s.qpp);
  // ALI3-P continues the filter's trajectory from the acceleration it carries (that of the
  // central point's last step), shifted at each point by the difference of the consistent
  // accelerations, which keeps their dependence on the state: the consistent q̈ itself at the
  // central point restarts the stiff tyre modes with a jump, from which some steps never
  // converged (docs/vehicle.md, UKF).
  if (resetPerPoint_) s.qpp += carriedShift_;
  if (resetPerPoint_) workspace.stepper->reset();
  if (!workspace.stepper->step(s, dt_).converged) ++limits;
  stateOf(s, propagated_.col(j));
  return limits;
}

void SigmaPointFilter::propagateSigmaPoints() {
  const Eigen::Index points = sigma_.cols();
  if (pool_) {
    pool_->run(points, pointWork_);
    for (const int hit : limitsHit_) health_.nonConvergedIterations += hit;
  } else {
    for (Eigen::Index j = 0; j < points; ++j) health_.nonConvergedIterations += propagatePoint(j);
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
void SigmaPointFilter::update(const Measurement& measurement) {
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

void SigmaPointFilter::step(const Measurement& measurement) {
  const auto fs = static_cast<Eigen::Index>(coordinates_.size());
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
  setPositions(state_.q, x_.head(fs));
  workspaces_[0].kinematics->setTime(state_.t);
  const auto position = workspaces_[0].kinematics->solvePosition(state_.q);
  if (!position.converged) ++health_.nonConvergedIterations;
  fullVelocity(x_.tail(fs), points_[0].qp, velocity_);
  workspaces_[0].kinematics->solveVelocity(velocity_, state_.qp);
  workspaces_[0].stepper->accelerations(state_.q, state_.qp, state_.t, state_.qpp);
  if (resetPerPoint_) {
    carriedShift_ = points_[0].qpp - state_.qpp;
    state_.qpp = points_[0].qpp;
  }
}

}  // namespace mbobs::filters

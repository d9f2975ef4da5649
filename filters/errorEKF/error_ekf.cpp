#include "error_ekf.hpp"

#include <utility>

#include <nlohmann/json.hpp>

#include "absolute_state.hpp"
#include "fixed_options.hpp"
#include "full_jacobian_transition.hpp"
#include "mbobs/index_ops.hpp"
#include "mbobs/plant_noise.hpp"

namespace mbobs::filters {

void ErrorEkf::initialize(const FilterSetup& setup) {
  begin(setup);
  const auto parameters =
      withFixedOptions(setup.parameters, variant_.fixed, parametersLocation(), name(), "errorEKF");
  const auto options =
      ErrorEkfOptions::read(parameters, parametersLocation(), *model_, NoiseParameters::defaultsFor(name(), *model_));
  resolved_ = options.resolved();
  chooseStrategies(options);
  makeSolvers(options);
  sizeWorkspaces(setup, options);
}

void ErrorEkf::chooseStrategies(const ErrorEkfOptions& options) {
  using Mode = ErrorEkfOptions::Correction;
  switch (options.correction) {
    case Mode::firstOrder: correct_ = &ErrorEkf::correctFirstOrder; break;
    case Mode::projected: correct_ = &ErrorEkf::correctProjected; break;
    case Mode::positionProblem: correct_ = &ErrorEkf::correctByPositionProblem; break;
  }
  // Only the position-problem correction keeps rows; the others linearise at every step.
  linearisationDue_ = options.correction == Mode::positionProblem ? &ErrorEkf::dueWhenStale : &ErrorEkf::dueAtEveryStep;
  linearisationRefresh_ = options.linearisationRefresh;
  estimated_ = options.estimated;
  excludedDofs_ = options.excluded;
  quasiStaticColumns_ = options.quasiStaticColumns;
  subset_ = estimated_.size() < static_cast<std::size_t>(model_->dofCount());
  heading_ = options.heading;
  accelerationSensors_ = sensors_->dependsOnAcceleration();
  dynamicAcceleration_ =
      accelerationSensors_ && options.accelerationJacobian == ErrorEkfOptions::Linearisation::dynamic;
  dynamicTransition_ = options.transition == ErrorEkfOptions::Transition::dynamic;
  const bool exact = options.transition == ErrorEkfOptions::Transition::exact;
  prepareTransition_ = exact ? &ErrorEkf::buildExactTransition : &ErrorEkf::keepTransition;
  keepState_ = variant_.absoluteState ? &ErrorEkf::keepAbsoluteState : &ErrorEkf::keepErrorState;
  sensitivityRefresh_ = options.sensitivityRefresh;
  haveDynamicTransition_ = false;
  readingStepsSinceSensitivity_ = 0;
  haveQuasiStatic_ = false;
  stepIndex_ = 0;
  phases_ = {};
}

void ErrorEkf::makeSolvers(const ErrorEkfOptions& options) {
  if (options.formulation == ErrorEkfOptions::Formulation::ali3p) {
    Ali3pOptions ali3p;
    ali3p.linearSolver = options.linearSolver;
    ali3p.sparseTangent = options.sparseTangent;
    ali3p.penalty = options.penalty;
    ali3p.startFromGivenAcceleration = options.startFromGivenAcceleration;
    stepper_ = makeAli3p(*model_, ali3p);
  } else {
    stepper_ = makeFormulation(*model_, "matrixr");
  }
  stepper_->reset();
  PositionSolverOptions kinematicsOptions;
  kinematicsOptions.linearSolver = options.linearSolver;
  derivatives_ = std::make_unique<KinematicDerivatives>(*model_, kinematicsOptions);
  kinematics_ = std::make_unique<Kinematics>(*model_, kinematicsOptions);
  if (dynamicAcceleration_ || dynamicTransition_ || !quasiStaticColumns_.empty())
    sensitivity_ = AccelerationSensitivity(*model_, options.kinematicOnly);
  exact_.reset();
  if (options.transition == ErrorEkfOptions::Transition::exact) exact_ = std::make_unique<DynamicDerivatives>(*model_);
}

void ErrorEkf::sizeWorkspaces(const FilterSetup& setup, const ErrorEkfOptions& options) {
  const int n = model_->coordinateCount();
  const int f = model_->dofCount();
  const int p = sensors_->dimension();
  const int e = static_cast<int>(estimated_.size());
  update_ = std::make_unique<KalmanUpdate>(2 * e, p);
  update_->setGates(setup.gateChi2);
  update_->setSequential(options.sequentialUpdate);
  layout_ = dofStateLayout(f);
  layout_.position.assign(static_cast<std::size_t>(f), -1);
  layout_.velocity.assign(static_cast<std::size_t>(f), -1);
  for (int k = 0; k < e; ++k) {
    layout_.position[static_cast<std::size_t>(estimated_[static_cast<std::size_t>(k)])] = k;
    layout_.velocity[static_cast<std::size_t>(estimated_[static_cast<std::size_t>(k)])] = e + k;
  }
  const auto perDof = estimatedNoise(options.noise.dofState(*model_));
  P_ = Eigen::MatrixXd::Zero(2 * e, 2 * e);
  P_.diagonal().head(e) = perDof.initVarZ;
  P_.diagonal().tail(e) = perDof.initVarZp;
  Qd_ = vanLoanPlantNoise(perDof.qa, perDof.qb, dt_);
  Hlinear_ = Eigen::MatrixXd::Zero(p, 2 * f);
  linearisedAt_.assign(static_cast<std::size_t>(p), kNeverLinearised);
  rowNeedsLinearisation_ = Available::Constant(p, false);
  // Rows of sensors without a reading keep their last values (SensorSet::jacobians with a
  // mask): zero until first written.
  hq_ = Eigen::MatrixXd::Zero(p, n);
  hqp_ = Eigen::MatrixXd::Zero(p, n);
  hqpp_ = Eigen::MatrixXd::Zero(p, n);
  Hfull_ = Eigen::MatrixXd::Zero(p, 2 * f);
  H_ = Eigen::MatrixXd::Zero(p, 2 * e);
  hzpp_ = Eigen::MatrixXd::Zero(p, f);
  scratch_.resize(2 * e, 2 * e);
  F_ = Eigen::MatrixXd::Identity(2 * e, 2 * e);
  F_.topRightCorner(e, e).diagonal().setConstant(dt_);
  const auto x = static_cast<Eigen::Index>(excludedDofs_.size());
  const auto c = static_cast<Eigen::Index>(quasiStaticColumns_.size());
  // Sized here (empty without quasi_static_dofs): the first evaluation allocates nothing.
  quasiStatic_ = Eigen::MatrixXd::Zero(c > 0 ? x : 0, c);
  if (c > 0) {
    excludedStiffness_.resize(x, x);
    drivingStiffness_.resize(x, c);
    excludedStiffnessLu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(x);
  }
  if (dynamicTransition_) {
    transitionLhs_.resize(2 * e, 2 * e);
    transitionRhs_.resize(2 * e, 2 * e);
    transitionLu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(2 * e);
  }
  variance_ = setup.measurementStd.array().square();
  predicted_.resize(p);
  innovation_.resize(p);
  dx_.resize(2 * e);
  absolutePrior_.resize(2 * e);
  absolutePosterior_.resize(2 * e);
  dxFull_ = Eigen::VectorXd::Zero(2 * f);
  zp_.resize(f);
}

bool ErrorEkf::needsLinearisation(Eigen::Index channel) const {
  for (const int d : model_->dependentIndices())
    if (hq_(channel, d) != 0.0 || hqp_(channel, d) != 0.0 || hqpp_(channel, d) != 0.0) return true;
  if (dynamicAcceleration_)
    for (Eigen::Index k = 0; k < hqpp_.cols(); ++k)
      if (hqpp_(channel, k) != 0.0) return true;
  return false;
}

void ErrorEkf::buildTransition() {
  // A = [0 I; ∂z̈/∂z ∂z̈/∂ż] on the estimated DOFs (the excluded ones' couplings are left out, as
  // their errors are). The trapezoidal rule on δẋ = A δx gives (I − Δt/2·A) δx' = (I + Δt/2·A) δx.
  const int e = static_cast<int>(estimated_.size());
  const double half = 0.5 * dt_;
  const auto& byPosition = sensitivity_.byPosition();
  const auto& byVelocity = sensitivity_.byVelocity();
  transitionLhs_.setIdentity();
  transitionRhs_.setIdentity();
  for (int k = 0; k < e; ++k) {
    transitionLhs_(k, e + k) = -half;
    transitionRhs_(k, e + k) = half;
    const int row = estimated_[static_cast<std::size_t>(k)];
    for (int l = 0; l < e; ++l) {
      const int column = estimated_[static_cast<std::size_t>(l)];
      transitionLhs_(e + k, l) = -half * byPosition(row, column);
      transitionRhs_(e + k, l) = half * byPosition(row, column);
      transitionLhs_(e + k, e + l) -= half * byVelocity(row, column);
      transitionRhs_(e + k, e + l) += half * byVelocity(row, column);
    }
  }
  transitionLu_.compute(transitionLhs_);
  F_.noalias() = transitionLu_.solve(transitionRhs_);
  if (!F_.allFinite())
    throw NumericalError("errorEKF \"transition\": \"dynamic\": I − Δt/2·A is singular at t = " +
                         std::to_string(state_.t) + " s");
  haveDynamicTransition_ = true;
}

void ErrorEkf::buildQuasiStaticResponse() {
  // Static equilibrium of the excluded DOFs under a displacement of the driving ones:
  // K̄_EE δz_E + K̄_Ej δz_j = 0 (K̄ = RᵀKR at the predicted state).
  const auto& stiffness = sensitivity_.reducedStiffness();
  const auto x = static_cast<Eigen::Index>(excludedDofs_.size());
  for (Eigen::Index a = 0; a < x; ++a) {
    const int row = excludedDofs_[static_cast<std::size_t>(a)];
    for (Eigen::Index b = 0; b < x; ++b) excludedStiffness_(a, b) = stiffness(row, excludedDofs_[static_cast<std::size_t>(b)]);
    for (Eigen::Index c = 0; c < drivingStiffness_.cols(); ++c)
      drivingStiffness_(a, c) =
          -stiffness(row, estimated_[static_cast<std::size_t>(quasiStaticColumns_[static_cast<std::size_t>(c)])]);
  }
  excludedStiffnessLu_.compute(excludedStiffness_);
  quasiStatic_.noalias() = excludedStiffnessLu_.solve(drivingStiffness_);
  if (!quasiStatic_.allFinite())
    throw NumericalError("errorEKF quasi_static_dofs: the excluded DOFs' reduced stiffness K̄_EE is singular at t = " +
                         std::to_string(state_.t) + " s (do they all have a stiffness, e.g. springs or tyres?)");
  haveQuasiStatic_ = true;
}

void ErrorEkf::buildExactTransition() {
  // At the previous corrected estimate, before the multibody step (as the toolbox's full_jac).
  exact_->compute(state_.q, state_.qp, state_.t, stepper_->extraForce());
  const Eigen::Index f = model_->dofCount();
  F_.setIdentity();
  F_.topRightCorner(f, f).diagonal().setConstant(dt_);
  addFullJacobianTerms(F_, exact_->byPosition(), exact_->byVelocity(), dt_);
  haveDynamicTransition_ = true;
}

void ErrorEkf::keepAbsoluteState() {
  // X⁻ = [z; ż] of the prediction (all DOFs: "exact" has no excluded ones), X⁺ = X⁻ + Kν.
  const auto& ind = model_->independentIndices();
  const Eigen::Index f = model_->dofCount();
  for (Eigen::Index k = 0; k < f; ++k) {
    absolutePrior_[k] = state_.q[ind[static_cast<std::size_t>(k)]];
    absolutePrior_[f + k] = state_.qp[ind[static_cast<std::size_t>(k)]];
  }
  throughAbsoluteState(absolutePrior_, dx_, absolutePosterior_);
}

NoiseParameters::DofState ErrorEkf::estimatedNoise(const NoiseParameters::DofState& all) const {
  const auto e = static_cast<Eigen::Index>(estimated_.size());
  NoiseParameters::DofState out{Eigen::VectorXd(e), Eigen::VectorXd(e), Eigen::VectorXd(e), Eigen::VectorXd(e)};
  for (Eigen::Index k = 0; k < e; ++k) {
    const int j = estimated_[static_cast<std::size_t>(k)];
    out.initVarZ[k] = all.initVarZ[j];
    out.initVarZp[k] = all.initVarZp[j];
    out.qa[k] = all.qa[j];
    out.qb[k] = all.qb[j];
  }
  return out;
}

namespace {
// The projected correction: one modified-Newton step (Φd of the predicted state, no
// refactorization), which leaves ‖Φ‖ = O(|δz|³); more steps converge only linearly (slowly on
// long chains, whose Φd changes most with δz) and did not reduce the next ALI3-P step's Newton
// iterations further in the benchmarks (bench/bench_steps.cpp), so one it is.
constexpr double kProjectionTolerance = 1e-13;  // ‖Φ‖₂ below which the step is skipped (m²)
// out += A·x (A n×f, x f entries) by plain loops: f is small, and Eigen's product of a dynamic
// matrix costs more in dispatch than the n·f multiply-adds on the linkages.
void addProduct(const Eigen::MatrixXd& A, const double* x, Eigen::VectorXd& out) {
  const Eigen::Index n = A.rows();
  const double* column = A.data();
  double* target = out.data();
  for (Eigen::Index k = 0; k < A.cols(); ++k, column += n) {
    const double xk = x[k];
    for (Eigen::Index i = 0; i < n; ++i) target[i] += column[i] * xk;
  }
}
}  // namespace

void ErrorEkf::lap(double& total) {
  // Adds the time since mark_ to `total` (seconds) and moves mark_ to now.
  const auto now = PhaseClock::now();
  total += std::chrono::duration<double>(now - mark_).count();
  mark_ = now;
}

void ErrorEkf::step(const Measurement& measurement) {
  ++stepIndex_;
  timing_ = phaseTiming_;  // off: four untaken branches per step
  if (timing_) mark_ = PhaseClock::now();
  (this->*prepareTransition_)();
  // 1. Multibody prediction of the filter's model.
  const auto report = stepper_->step(state_, dt_);
  if (!report.converged) ++health_.nonConvergedIterations;
  phases_.dynamicsIterations += report.iterations;
  if (timing_) lap(phases_.dynamics);
  // 2. Error-state prediction: δx⁻ = 0, P⁻ = F P Fᵀ + Qd.
  predictCovariance();
  if (heading_.active()) heading_.predict(P_, state_, model_->independentIndices(), dt_);
  // 3. Update with the readings at this instant, linearised at the predicted state.
  dx_.setZero();
  update_->clear();
  if (measurement.any()) updateWithReadings(measurement);
  spreadCorrection();
  if (!isPositiveDefinite(P_, scratch_)) ++health_.notPositiveDefinite;
  if (timing_) lap(phases_.update);
  // 4. Correction on the manifold, then the error is reset (implicitly: δx⁻ = 0 next step).
  (this->*correct_)(measurement);
  if (timing_) {
    lap(phases_.correction);
    ++phases_.steps;
  }
}

void ErrorEkf::predictCovariance() {
  if (haveDynamicTransition_) {
    scratch_.noalias() = F_ * P_;
    P_.noalias() = scratch_ * F_.transpose();
    P_ += Qd_;
    return;
  }
  // With F = [I Δt·I; 0 I] and P in blocks [A B; C D] (e × e each), F P Fᵀ = [(A + Δt C) +
  // Δt (B + Δt D), B + Δt D; C + Δt D, D]: O(e²) instead of two O(e³) products (the same sums in
  // the same order), by plain loops: e is 1 or 2 on the linkages, where block expressions cost
  // more in dispatch than in arithmetic.
  const Eigen::Index e = static_cast<Eigen::Index>(estimated_.size()), size = 2 * e;
  double* p = P_.data();
  const double* qd = Qd_.data();
  for (Eigen::Index j = 0; j < e; ++j)
    for (Eigen::Index i = 0; i < e; ++i) {
      double& A = p[j * size + i];
      double& B = p[(e + j) * size + i];
      double& C = p[j * size + e + i];
      const double D = p[(e + j) * size + e + i];
      A = (A + dt_ * C) + dt_ * (B + dt_ * D);
      B += dt_ * D;
      C += dt_ * D;
    }
  for (Eigen::Index k = 0; k < size * size; ++k) p[k] += qd[k];
}

void ErrorEkf::updateWithReadings(const Measurement& measurement) {
  if (timing_) lap(phases_.update);
  // Only the sensors with a reading are evaluated. Without acceleration sensors only R and
  // ∂q̇/∂z enter H (the ∂q̈ terms are multiplied by hq̈ = 0).
  const auto& available = measurement.available;
  sensors_->measureWithJacobians(state_.q, state_.qp, state_.qpp, predicted_, hq_, hqp_, hqpp_, available);
  // A reading that sees a dependent coordinate (or, with the dynamic acceleration Jacobian, an
  // acceleration) needs the linearisation: R and ∂q̇/∂z (and ∂q̈/∂z and the sensitivity).
  // Readings of independent coordinates alone (a vehicle's wheel Hall sensors) need none of
  // it: R's independent rows are the identity and those of ∂q̇/∂z, ∂q̈/∂z zero, so their H is
  // the sensors' own independent columns, exactly, at every step.
  const bool due = (this->*linearisationDue_)(available);
  const bool refresh = sensitivityDue(due);
  if (due || refresh)
    linearise(available, refresh);
  else
    keepIndependentRows(available);
  const Eigen::MatrixXd& H = assembleJacobian();
  if (timing_) lap(phases_.jacobians);
  sensors_->innovation(measurement.values, predicted_, innovation_);
  update_->apply(P_, H, innovation_, variance_, measurement.available, dx_, health_);
  (this->*keepState_)();
}

bool ErrorEkf::dueAtEveryStep(const Available&) { return true; }

bool ErrorEkf::dueWhenStale(const Available& available) {
  // A row of H that needs the linearisation is re-evaluated once it is
  // linearisation_refresh_steps old, and kept in between.
  bool stale = false;
  for (Eigen::Index c = 0; c < available.size(); ++c) {
    if (!available[c]) continue;
    const bool needs = needsLinearisation(c);
    rowNeedsLinearisation_[c] = needs;
    stale = stale || (needs && stepIndex_ - linearisedAt_[static_cast<std::size_t>(c)] >= linearisationRefresh_);
  }
  return stale;
}

bool ErrorEkf::sensitivityDue(bool linearise) {
  // The dynamic transition and the quasi-static response are refreshed from the sensitivity at
  // this predicted state: at every step that evaluates it for the acceleration readings, else
  // every n-th reading step.
  const bool linearisedModel = dynamicTransition_ || !quasiStaticColumns_.empty();
  return linearisedModel && ((dynamicAcceleration_ && linearise) || ++readingStepsSinceSensitivity_ >= sensitivityRefresh_ ||
                             (!quasiStaticColumns_.empty() && !haveQuasiStatic_));
}

void ErrorEkf::linearise(const Available& available, bool refresh) {
  const int f = model_->dofCount();
  // Φq as ALI3-P left it (its last iterate, within its tolerance of q) where it keeps one: the
  // linkages' dense path (an evaluation, Kinematics::evaluateJacobian, costs about 470
  // instructions on the four-bar against the filter's own 6 k a step, 790 of 12 k on the
  // five-bar; callgrind, 2026-12-22).
  const Eigen::MatrixXd* constraintJacobian = stepper_->lastConstraintJacobian();
  if (accelerationSensors_)
    derivatives_->compute(state_.q, state_.qp, state_.qpp, state_.t, constraintJacobian);
  else
    derivatives_->computeVelocityLevel(state_.q, state_.qp, state_.t, constraintJacobian);
  derivatives_->independentJacobians(hq_, hqp_, hqpp_, Hlinear_.leftCols(f), Hlinear_.rightCols(f), hzpp_);
  if (dynamicAcceleration_ || refresh) sensitivity_.compute(state_.q, state_.qp, state_.t, derivatives_->R());
  if (refresh) {
    if (dynamicTransition_) buildTransition();
    if (!quasiStaticColumns_.empty()) buildQuasiStaticResponse();
    readingStepsSinceSensitivity_ = 0;
  }
  if (dynamicAcceleration_) {
    Hlinear_.leftCols(f).noalias() += hzpp_ * sensitivity_.byPosition();
    Hlinear_.rightCols(f).noalias() += hzpp_ * sensitivity_.byVelocity();
  }
  for (Eigen::Index c = 0; c < available.size(); ++c)
    if (available[c]) linearisedAt_[static_cast<std::size_t>(c)] = stepIndex_;
  ++phases_.linearisations;
}

void ErrorEkf::keepIndependentRows(const Available& available) {
  const int f = model_->dofCount();
  const auto& ind = model_->independentIndices();
  for (Eigen::Index c = 0; c < available.size(); ++c) {
    if (!available[c] || rowNeedsLinearisation_[c]) continue;  // the latter keep their rows
    for (int k = 0; k < f; ++k) {
      const auto j = static_cast<Eigen::Index>(ind[static_cast<std::size_t>(k)]);
      Hlinear_(c, k) = hq_(c, j);
      Hlinear_(c, f + k) = hqp_(c, j);
    }
  }
}

const Eigen::MatrixXd& ErrorEkf::assembleJacobian() {
  // H of every DOF: the kept linearisation, plus the heading_velocity terms if any (on a copy,
  // so that the kept rows stay without them); then the estimated DOFs' columns.
  const int f = model_->dofCount();
  const Eigen::MatrixXd* full = &Hlinear_;
  if (heading_.active()) {
    Hfull_ = Hlinear_;
    heading_.addToJacobian(Hfull_, f, state_, model_->independentIndices());
    full = &Hfull_;
  }
  if (!subset_) return *full;
  const int e = static_cast<int>(estimated_.size());
  for (int k = 0; k < e; ++k) {
    const int j = estimated_[static_cast<std::size_t>(k)];
    H_.col(k) = full->col(j);
    H_.col(e + k) = full->col(f + j);
  }
  return H_;
}

void ErrorEkf::spreadCorrection() {
  if (!subset_) {
    dxFull_ = dx_;
    return;
  }
  const int f = model_->dofCount();
  const int e = static_cast<int>(estimated_.size());
  dxFull_.setZero();
  for (int k = 0; k < e; ++k) {
    const int j = estimated_[static_cast<std::size_t>(k)];
    dxFull_[j] = dx_[k];
    dxFull_[f + j] = dx_[e + k];
  }
  // The excluded DOFs' quasi-static response to the corrections of the quasi-static DOFs.
  for (Eigen::Index c = 0; c < quasiStatic_.cols(); ++c) {
    const int k = quasiStaticColumns_[static_cast<std::size_t>(c)];
    for (Eigen::Index a = 0; a < quasiStatic_.rows(); ++a) {
      const int j = excludedDofs_[static_cast<std::size_t>(a)];
      dxFull_[j] += quasiStatic_(a, c) * dx_[k];
      dxFull_[f + j] += quasiStatic_(a, c) * dx_[e + k];
    }
  }
}

void ErrorEkf::correctProjected(const Measurement& measurement) {
  // Everything at the predicted state q_MB, one factorization of Φd per step (the one R and
  // ∂q̇/∂z were computed with); without readings δx = 0 and the prediction stands.
  if (!measurement.any()) return;
  const int f = model_->dofCount();
  // q = q_MB + R δz violates Φ = 0 at second order in δz; a Newton step on the dependent
  // coordinates with Φd(q_MB), O(δz) away from Φd(q), leaves O(δz³), so the next ALI3-P step
  // starts (nearly) on the manifold as the bare simulation does: its first iteration no longer
  // has to restore the constraints. One constraint evaluation and one solve.
  addProduct(derivatives_->R(), dxFull_.data(), state_.q);
  // (Not converged to the tolerance in one step is the normal case, not a health event.)
  derivatives_->kinematics().projectPositionOnce(state_.q, kProjectionTolerance);
  // The velocity problem at the corrected q to first order: q̇(q_MB + R δz, ż + δż) =
  // q̇_MB + R δż + ∂q̇/∂z δz + O(δx²); the independent entries are ż + δż exactly.
  addProduct(derivatives_->R(), dxFull_.data() + f, state_.qp);
  addProduct(derivatives_->velocityByPosition(), dxFull_.data(), state_.qp);
}

void ErrorEkf::correctFirstOrder(const Measurement& measurement) {
  // q += R δz as the reference, R at the predicted state (from the update's linearisation).
  correctVelocities();
  if (measurement.any()) addProduct(derivatives_->R(), dxFull_.data(), state_.q);
  kinematics_->factorizeAt(state_.q);  // R at the corrected q is not needed
  kinematics_->solveVelocity(zp_, state_.qp);
}

void ErrorEkf::correctByPositionProblem(const Measurement&) {
  // z += δz, then the position problem: for large corrections such as GPS fixes.
  correctVelocities();
  scatterAdd(dxFull_.head(model_->dofCount()), model_->independentIndices(), state_.q);
  const auto position = kinematics_->solvePosition(state_.q, false);  // R at the corrected q is not needed
  if (!position.converged) ++health_.nonConvergedIterations;
  kinematics_->solveVelocity(zp_, state_.qp);
}

void ErrorEkf::correctVelocities() {
  // The corrected independent velocities ż + δż (turned with the heading if configured).
  const int f = model_->dofCount();
  gather(state_.qp, model_->independentIndices(), zp_);
  if (heading_.active()) heading_.turnVelocity(dxFull_, zp_);
  zp_ += dxFull_.tail(f);
  kinematics_->setTime(state_.t);
}

}  // namespace mbobs::filters

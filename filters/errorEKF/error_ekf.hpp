#pragma once
/// errorEKF: the indirect (error-state) EKF on the constraint manifold (the toolbox's
/// mbeEstimatorIncrManifold; Sanjurjo et al., "Accuracy and efficiency comparison of various
/// nonlinear Kalman filters applied to multibody models", Nonlinear Dyn. 88 (2017); Sanjurjo,
/// Dopico, Luaces, Naya, MSSP, doi:10.1016/j.ymssp.2017.12.041).
///
/// A plain multibody simulation of the filter's model (ALI3-P by default) predicts the state;
/// a linear KF on the errors [δz; δż] (2f) with F = [I Δt·I; 0 I] and Van Loan plant noise
/// estimates the error from the readings; the simulation is corrected on the manifold and the
/// error reset to zero. Parameters (JSON): the NoiseParameters keys (init_var_z, init_var_zp,
/// transition_noise_zp, transition_noise_zpp are used), "formulation" ("ali3p" | "matrixr"),
/// "correction" ("first_order": q += R δz as the reference | "projected": q += R δz, one Newton
/// step back onto Φ = 0 and q̇ += R δż + ∂q̇/∂z δz, all with the Φd factorized at the predicted
/// state, nothing at steps without readings: one factorization a step and no extra ALI3-P
/// iteration, equal to the reference to first order in δx | "position_problem": z += δz then
/// the position problem, for large corrections such as GPS fixes), "linear_solver" ("auto" |
/// "dense" | "sparse": the linear algebra of ALI3-P's tangent matrix and of the kinematics; auto
/// is dense on the linkages and sparse on large models with a sparse structure), "sparse_tangent"
/// ("auto" | "cholesky" | "lu": Ali3pOptions::SparseTangent, ALI3-P's tangent on the sparse
/// path), "update"
/// ("batch": one Cholesky of S | "sequential": one scalar reading at a time, as the vehicle
/// observer of the seed paper), "excluded_dofs" (names of independent coordinates whose errors
/// are not estimated, e.g. a vehicle's suspension travels that no sensor observes: they follow
/// the dynamics, and the state has 2(f − excluded) entries), "start_acceleration" ("zero": the
/// first ALI3-P step assumes q̈ = 0 before it, as the reference | "given": it starts from the
/// initial estimate's q̈, second-order accurate; the reference start excites the stiff modes of a
/// model with tyres, whose trapezoidal ringing never decays), "heading_velocity" ({"angle":
/// DOF, "velocity": [DOF, DOF]}: a correction of the angle also turns that velocity, see
/// heading_velocity.hpp), "acceleration_jacobian" ("kinematic" | "dynamic": acceleration readings
/// also see the state error through the forces, acceleration_sensitivity.hpp),
/// "acceleration_kinematic_dofs" (DOF names without that position term), "transition"
/// ("kinematic": F = [I Δt·I; 0 I], the reference | "dynamic": F from the filter's model
/// linearised, δz̈ ≈ ∂z̈/∂z δz + ∂z̈/∂ż δż (acceleration_sensitivity.hpp) on the estimated DOFs,
/// discretised by the trapezoidal rule as ALI3-P integrates: F = (I − Δt/2·A)⁻¹(I + Δt/2·A)
/// | "exact": the toolbox's mbeEstimatorIncrManifold_full_jac (errorEKF_EJ): the exact ∂z̈/∂z,
/// ∂z̈/∂ż of the matrix-R dynamics (DynamicDerivatives) at the previous corrected estimate, before
/// the multibody step, at every step, F = [I + Δt²/2·A_z, Δt·I + Δt²/2·A_ż; Δt·A_z, I + Δt·A_ż]
/// (full_jacobian_transition.hpp); no excluded_dofs).
/// On a vehicle the chassis speed and the wheel spins are tied by the tyres' slip stiffness
/// (a mode of about a millisecond); with the kinematic F their errors are independent and each
/// correction changes the slip, "dynamic" corrects them together), "quasi_static_dofs" (names
/// of estimated DOFs whose corrections also move the excluded DOFs to their quasi-static
/// response, δz_E = −K̄_EE⁻¹ K̄_Ej δz_j and the same for δż, K̄ = RᵀKR: a vehicle moved in x, y
/// by a GPS correction settles on the terrain under its new position instead of keeping its
/// height, pitch and roll), "sensitivity_refresh_steps" (n ≥ 1, only with "transition":
/// "dynamic" or "quasi_static_dofs": the linearisation they use is evaluated at every n-th step
/// with readings, and at every step whose acceleration readings evaluate it anyway),
/// "linearisation_refresh_steps" (n ≥ 1, default 1; above 1 only with "correction":
/// "position_problem"): the rows of H of readings that need the linearisation (a non-zero of
/// their sensor Jacobian in a dependent coordinate, or an acceleration with the dynamic
/// Jacobian: a vehicle's IMU) are re-evaluated, with R, ∂q̇/∂z, ∂q̈/∂z and the sensitivity, once
/// they are n steps old, and kept in between; h is evaluated afresh at every reading, and rows
/// of independent coordinates alone are exact at every step. init_var_z, init_var_zp
/// and the two transition noises may be objects keyed by DOF name (NoiseParameters::PerDof).
/// Supports FilterSetup::gateChi2.
///
/// Cost: without acceleration sensors the sensor Jacobians need only R and ∂q̇/∂z
/// (KinematicDerivatives::computeVelocityLevel), so a step is one ALI3-P step plus O(n) work
/// for a fixed number of DOFs and channels on the sparse path. Only the sensors with a reading
/// are evaluated, and at a step whose readings see only independent coordinates (a vehicle's
/// wheel angles between GPS fixes) R and ∂q̇/∂z are skipped as well, unless the correction
/// ("first_order", "projected") or a refresh of the sensitivity needs them. "acceleration_jacobian": "dynamic"
/// adds M, K and C and their products with R at every linearisation with acceleration readings:
/// on their sparse patterns, O(nnz·f + n·f²), for a model with a sparse structure; dense
/// (O(n²f)) otherwise. With "linearisation_refresh_steps" n all of that comes once in n steps.
/// On the dense path R and ∂q̇/∂z are built on the Φq ALI3-P ended its step with
/// (TimeStepper::lastConstraintJacobian, within its Newton tolerance of q) instead of a fresh
/// evaluation.
#include <chrono>
#include <memory>
#include <utility>

#include <Eigen/LU>

#include "acceleration_sensitivity.hpp"
#include "error_ekf_options.hpp"
#include "heading_velocity.hpp"
#include "kalman_update.hpp"
#include "mbobs/dynamic_derivatives.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/filter_base.hpp"
#include "mbobs/kinematic_derivatives.hpp"
#include "noise_parameters.hpp"

namespace mbobs::filters {

/// A toolbox estimator that is errorEKF with options fixed (errorEKF_EJ, Direct_eEKF_FJ: their
/// plugins' folders): its name, the option values it fixes (a user may repeat them, not change
/// them), and whether it keeps the absolute state X = [z; ż] (absolute_state.hpp).
struct ErrorEkfVariant {
  std::string name = "errorEKF";
  nlohmann::json fixed = nlohmann::json::object();
  bool absoluteState = false;
};

class ErrorEkf final : public FilterBase {
public:
  ErrorEkf() = default;
  explicit ErrorEkf(ErrorEkfVariant variant) : variant_(std::move(variant)) {}
  /// Time spent in each phase of step() (seconds, summed over the timed steps): the multibody
  /// prediction, the kinematic derivatives and sensor model with their Jacobians, the covariance
  /// prediction and Kalman update, and the correction on the manifold. Measured only while
  /// setPhaseTiming(true) (a few clock reads per step); off by default, costing nothing.
  struct PhaseTimes {
    double dynamics = 0.0, jacobians = 0.0, update = 0.0, correction = 0.0;
    long steps = 0;
    long dynamicsIterations = 0;  ///< Newton iterations of the multibody steps (counted always)
    long linearisations = 0;      ///< steps that evaluated R, ∂q̇/∂z, … for H (counted always)
  };
  void setPhaseTiming(bool on) { phaseTiming_ = on; }
  const PhaseTimes& phaseTimes() const { return phases_; }
  void resetPhaseTimes() { phases_ = {}; }

  std::string name() const override { return variant_.name; }
  /// The noise keys this filter reads (mbobs tune).
  std::vector<TunableParameter> tunableParameters() const override { return NoiseParameters::tunable(NoiseParameters::dofStateKeys()); }
  void initialize(const FilterSetup& setup) override;
  void step(const Measurement& measurement) override;
  Eigen::VectorXd lastInnovation() const override { return update_->appliedInnovation(); }
  double lastNis() const override { return update_->nis(); }
  /// The error-state transition F (2e×2e, layout()) the last prediction used ("exact") or the
  /// next one uses: [I Δt·I; 0 I] until a "dynamic" or "exact" transition has been evaluated.
  const Eigen::MatrixXd& transition() const { return F_; }
  /// "quasi_static_dofs": rows = excluded DOFs (in independentIndices() order), columns = the
  /// quasi-static DOFs (in the order given): ∂z_E/∂z_j; zero until first evaluated (at the first
  /// step with readings), empty without quasi_static_dofs.
  const Eigen::MatrixXd& quasiStaticResponse() const { return quasiStatic_; }

private:
  using Available = Eigen::Array<bool, Eigen::Dynamic, 1>;
  // The strategies, chosen once in initialize() from the options:
  //  - the correction on the manifold ("correction"), step 4;
  //  - whether the rows of H that need the linearisation are due for it at this step: at every
  //    step with readings (first_order, projected: they correct through R anyway), or once they
  //    are linearisation_refresh_steps old (position_problem keeps them in between).
  using Correction = void (ErrorEkf::*)(const Measurement&);
  using LinearisationDue = bool (ErrorEkf::*)(const Available&);
  //  - the transition at the start of a step: kept, or the exact one at the corrected estimate;
  //  - the state the update keeps: the error δx = Kν, or the absolute X (the direct twin).
  using StepStrategy = void (ErrorEkf::*)();
  Correction correct_ = nullptr;
  LinearisationDue linearisationDue_ = nullptr;
  StepStrategy prepareTransition_ = nullptr, keepState_ = nullptr;
  void keepTransition() {}
  void buildExactTransition();
  void keepErrorState() {}
  void keepAbsoluteState();
  void correctFirstOrder(const Measurement& measurement);
  void correctProjected(const Measurement& measurement);
  void correctByPositionProblem(const Measurement& measurement);
  bool dueAtEveryStep(const Available& available);
  bool dueWhenStale(const Available& available);

  void chooseStrategies(const ErrorEkfOptions& options);
  void makeSolvers(const ErrorEkfOptions& options);
  void sizeWorkspaces(const FilterSetup& setup, const ErrorEkfOptions& options);
  // Step phases.
  void predictCovariance();
  void updateWithReadings(const Measurement& measurement);
  // Whether the dynamic transition and the quasi-static response are refreshed at this step.
  bool sensitivityDue(bool linearise);
  void linearise(const Available& available, bool refresh);
  void keepIndependentRows(const Available& available);
  // H of the estimated DOFs for the update: the kept linearisation with the heading terms.
  const Eigen::MatrixXd& assembleJacobian();
  // δx of every DOF into dxFull_ (zero for the excluded ones, plus their quasi-static response).
  void spreadCorrection();
  void correctVelocities();

  ErrorEkfVariant variant_;
  std::unique_ptr<DynamicDerivatives> exact_;  // "transition": "exact"
  Eigen::VectorXd absolutePrior_, absolutePosterior_;  // the direct twin's X⁻, X⁺
  bool subset_ = false;              // some DOFs excluded from the error state
  std::vector<int> estimated_;       // positions in independentIndices() of the estimated DOFs
  HeadingVelocity heading_;          // "heading_velocity" (inactive by default)
  bool dynamicAcceleration_ = false;  // "acceleration_jacobian": "dynamic" with acceleration sensors
  AccelerationSensitivity sensitivity_;
  NoiseParameters::DofState estimatedNoise(const NoiseParameters::DofState& all) const;
  bool accelerationSensors_ = false;
  // "transition": "dynamic": F_ is rebuilt from sensitivity_ (see buildTransition).
  bool dynamicTransition_ = false;
  bool haveDynamicTransition_ = false;  // F_ holds a dynamic transition (else [I Δt·I; 0 I])
  int sensitivityRefresh_ = 1;
  int readingStepsSinceSensitivity_ = 0;
  Eigen::MatrixXd F_, transitionLhs_, transitionRhs_;
  Eigen::PartialPivLU<Eigen::MatrixXd> transitionLu_;
  void buildTransition();
  // Whether the reading of `channel` needs R, ∂q̇/∂z, ∂q̈/∂z (a non-zero of its sensor Jacobians
  // in a dependent coordinate's column) or, with the dynamic acceleration Jacobian, the
  // sensitivity (a non-zero in its ∂h/∂q̈).
  bool needsLinearisation(Eigen::Index channel) const;
  // "linearisation_refresh_steps": Hlinear_ holds H without the heading_velocity terms, its rows
  // that need the linearisation as last evaluated (at step linearisedAt_[channel]).
  static constexpr long kNeverLinearised = -(1L << 40);
  int linearisationRefresh_ = 1;
  long stepIndex_ = 0;
  std::vector<long> linearisedAt_;
  Available rowNeedsLinearisation_;
  Eigen::MatrixXd Hlinear_;
  // "quasi_static_dofs": positions in the error state's DOF block of the driving DOFs, the
  // excluded DOFs (positions in independentIndices()), and −K̄_EE⁻¹K̄_Ej.
  std::vector<int> quasiStaticColumns_, excludedDofs_;
  Eigen::MatrixXd quasiStatic_, excludedStiffness_, drivingStiffness_;
  bool haveQuasiStatic_ = false;  // quasiStatic_ evaluated at least once
  Eigen::PartialPivLU<Eigen::MatrixXd> excludedStiffnessLu_;
  void buildQuasiStaticResponse();
  // Phase timing: timing_ is phaseTiming_ for the step under way, mark_ the last lap.
  using PhaseClock = std::chrono::steady_clock;
  bool phaseTiming_ = false, timing_ = false;
  PhaseClock::time_point mark_;
  void lap(double& total);
  PhaseTimes phases_;
  std::unique_ptr<TimeStepper> stepper_;
  std::unique_ptr<KinematicDerivatives> derivatives_;
  std::unique_ptr<Kinematics> kinematics_;
  std::unique_ptr<KalmanUpdate> update_;
  Eigen::MatrixXd Qd_, Hfull_, H_, hzpp_, hq_, hqp_, hqpp_, scratch_;
  Eigen::VectorXd variance_, predicted_, innovation_, dx_, dxFull_, zp_;
};

}  // namespace mbobs::filters

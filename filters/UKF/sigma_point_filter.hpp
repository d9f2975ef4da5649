#pragma once
/// The sigma-point filter on the independent coordinates that UKF and SSUKF share; they differ
/// in the sigma-point set (sigma_point_set.hpp), chosen by configure().
///
/// State X = [z; ż] (L = 2f), P (L×L). One step:
///  1. Sigma points of N(X, P) from S, the lower Cholesky factor of P (P = S Sᵀ), placed by the
///     set; column 0 is X.
///  2. Each point gets its own full state: q_j = position problem with z_j (from the filter's
///     current q), q̇_j = velocity problem with ż_j, q̈_j = the formulation's accelerations, then
///     one step of the filter's model (Lagrange–Baumgarte + trapezoidal on the independent
///     coordinates by default, as mbeDynFormulationLagrangeBaumgarte and integrate_one_timestep;
///     "integrator": "euler" for the demo variant; "ali3p") → X_j⁻ = [z_j⁺; ż_j⁺].
///  3. X⁻ = Σ w_m X_j⁻, P⁻ = Σ w_c (X_j⁻ − X⁻)(X_j⁻ − X⁻)ᵀ + Q_d (Van Loan of
///     transition_noise_zp, transition_noise_zpp, mbeEstimatorFilterBase).
///  4. If any channel has a reading: Y_j = h(q_j⁺, q̇_j⁺, q̈_j⁺) of the propagated points (not
///     redrawn), ȳ = Σ w_m Y_j, P_yy = Σ w_c (Y_j − ȳ)(Y_j − ȳ)ᵀ + Rn, P_xy = Σ w_c (X_j⁻ − X⁻)
///     (Y_j − ȳ)ᵀ, on the channels that have a finite reading only; K = P_xy P_yy⁻¹ (Cholesky
///     solve), X⁺ = X⁻ + K(y − ȳ), P⁺ = P⁻ − K P_yy Kᵀ (= P⁻ − P_xy Kᵀ), symmetrized.
///  5. q ← position problem at z⁺ (started from the propagated central point q₀⁺, the closest
///     consistent configuration), q̇ ← velocity problem with ż⁺, q̈ ← the formulation's
///     accelerations.
/// Rn = diag(measurementStd²) (κσ, element-wise).
///
/// Weighted means are evaluated as X₀ + Σ_{j≥1} w_m (X_j − X₀), algebraically Σ w_m X_j (the
/// weights sum to 1) but without summing terms of size 10⁶·|X| that cancel.
///
/// Workspaces: one stepper and one kinematics workspace serve every point (UKF; they keep no
/// state between points that changes a result, except the sparse LU's kept pivot sequences), or
/// each point has its own (SSUKF), so that the points can be stepped on several threads with
/// the same result at any thread count: point j always runs on workspace j, in the same order.
///
/// Non-positive-definite covariance (mbeEstimatorUKF: an error when any eigenvalue of P is
/// ≤ 1e-12, toolbox behaviour #30): at the start of each step P − min_eigenvalue·I is tested
/// with a Cholesky factorization; if it fails, the step counts in
/// FilterHealth::notPositiveDefinite (unless the end-of-step check of the previous step
/// already counted this P) and throws NumericalError, so the run stops as diverged.
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "kalman_update.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/filter_base.hpp"
#include "mbobs/json_reader.hpp"
#include "mbobs/kinematics.hpp"
#include "noise_parameters.hpp"
#include "sigma_point_set.hpp"

namespace mbobs::filters {

class PointPool;

/// The keys every sigma-point filter reads (docs/filters.md, UKF): the noise, "integrator"
/// ("trapezoidal" | "euler" | "ali3p"), "penalty" (ALI3-P's α, only with "ali3p"),
/// "baumgarte_epsilon", "baumgarte_omega", "trapezoidal_tolerance",
/// "trapezoidal_max_iterations", "min_eigenvalue", "excluded_dofs" (DOFs left out of the state:
/// every point takes the filter's current values of them, and the filter's estimate the values
/// the central point's step gives them, as errorEKF's excluded DOFs follow the dynamics).
struct SigmaPointOptions {
  enum class Integrator { trapezoidal, euler, ali3p };
  NoiseParameters noise;
  Integrator integrator = Integrator::trapezoidal;
  double penalty = Ali3pOptions{}.penalty;
  BaumgarteOptions baumgarte;
  TrapezoidalOptions trapezoidal;
  double minEigenvalue = 1e-12;
  std::vector<std::string> excludedNames;
  /// The positions in independentIndices() of the estimated DOFs (after check()).
  std::vector<int> estimatedDofs(const Model& model) const;
  /// Reads these keys from `reader`, which the filter then finishes after its own keys.
  static SigmaPointOptions read(JsonReader& reader, const NoiseParameters& noiseDefaults);
  /// The checks that need the whole object read (after reader.finish()); throws InputError.
  void check(const JsonReader& reader);
  void writeTo(nlohmann::json& out) const;

private:
  bool penaltyGiven_ = false;
  std::string integratorName_, excludedLocation_;
};

class SigmaPointFilter : public FilterBase {
public:
  SigmaPointFilter();
  ~SigmaPointFilter() override;
  void initialize(const FilterSetup& setup) override;
  void step(const Measurement& measurement) override;
  Eigen::VectorXd lastInnovation() const override { return nu_.head(applied_); }
  double lastNis() const override { return nis_; }
  const SigmaPointSet& sigmaPoints() const { return *set_; }

protected:
  /// What a filter chooses: its options, set, resolved parameters (for the manifest), and
  /// whether each point has its own workspace and on how many threads they run.
  struct Configuration {
    SigmaPointOptions options;
    std::unique_ptr<SigmaPointSet> set;
    nlohmann::json resolved;
    bool workspacePerPoint = false;
    int threads = 1;  ///< with workspacePerPoint only
  };
  /// Reads setup.parameters (location parametersLocation()); the set is for L = 2 × the
  /// estimated DOFs (SigmaPointOptions::estimatedDofs).
  virtual Configuration configure(const FilterSetup& setup) = 0;

private:
  /// One point's stepper and kinematics workspace.
  struct Workspace {
    std::unique_ptr<TimeStepper> stepper;
    std::unique_ptr<Kinematics> kinematics;
  };
  Workspace makeWorkspace(const SigmaPointOptions& options) const;
  /// The estimated DOFs and the layout; P0 and Q_d on them; the step's buffers.
  void chooseDofs(const SigmaPointOptions& options);
  void initialCovariance(const SigmaPointOptions& options);
  void sizeWorkspaces(Eigen::Index points, const Eigen::VectorXd& measurementStd);
  Workspace& workspaceOf(Eigen::Index point) {
    return workspaces_[workspaces_.size() == 1 ? 0 : static_cast<std::size_t>(point)];
  }
  /// out = [z; ż] of the estimated DOFs of a full state; q's estimated DOFs ← z.
  void stateOf(const State& s, VectorRef out) const;
  void setPositions(VectorRef q, ConstVectorRef z) const;
  /// Every DOF's velocity (f): the estimated ones from ż, the others from the q̇ `others`.
  void fullVelocity(ConstVectorRef zp, ConstVectorRef others, VectorRef out) const;
  void drawSigmaPoints();
  /// Point j's full state and its step; returns the iteration limits it hit (0–2).
  int propagatePoint(Eigen::Index j);
  void propagateSigmaPoints();
  void update(const Measurement& measurement);
  void throwNotPositiveDefinite();

  double minEigenvalue_ = 1e-12;
  std::vector<int> estimatedPositions_;  ///< of the estimated DOFs in independentIndices()
  std::vector<int> coordinates_;         ///< their coordinate indices
  Eigen::MatrixXd pointVelocities_;      ///< f × points: every DOF's ż of each point
  Eigen::VectorXd velocity_;             ///< f: every DOF's ż of the estimate
  Eigen::VectorXd carriedShift_;         ///< n: ALI3-P's carried q̈ − the consistent q̈ at the estimate
  std::unique_ptr<SigmaPointSet> set_;
  std::vector<State> points_;  ///< full state of each sigma point
  std::vector<Workspace> workspaces_;
  std::vector<int> limitsHit_;  ///< per point, summed after the (possibly parallel) steps
  std::unique_ptr<PointPool> pool_;
  std::function<void(long)> pointWork_ = [this](long j) { limitsHit_[static_cast<std::size_t>(j)] = propagatePoint(j); };
  bool resetPerPoint_ = false;  // "integrator": "ali3p": the stepper reset before each point's step
  Eigen::MatrixXd Qd_, chol_, scratch_;
  Eigen::MatrixXd sigma_, propagated_, dev_, weighted_;     // L × points
  Eigen::MatrixXd measured_, measuredDev_;                  // p × points
  Eigen::MatrixXd dY_, dYw_;                                // p × points, first k rows used
  Eigen::MatrixXd Pyy_, Pxy_, Kt_;                          // p×p, L×p, p×L
  Eigen::VectorXd wm_, wc_, x_, meanY_, fullInnovation_, whitened_, nu_, rn_, variance_, dx_;
  Eigen::Index applied_ = 0;
  double nis_ = std::numeric_limits<double>::quiet_NaN();
  bool lastCheckFailed_ = false;
};

}  // namespace mbobs::filters

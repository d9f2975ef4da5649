#pragma once
/// UKF: the unscented Kalman filter on the independent coordinates (the toolbox's
/// mbeEstimatorUKF; Sanjurjo et al., "Accuracy and efficiency comparison of various nonlinear
/// Kalman filters applied to multibody models", Nonlinear Dyn. 88 (2017)).
///
/// State X = [z; ż] (L = 2f), P (L×L). One step:
///  1. Sigma points of N(X, P): S = lower Cholesky factor of P (P = S Sᵀ), X₀ = X,
///     X₂ᵢ₋₁ = X + γ·S(:, i), X₂ᵢ = X − γ·S(:, i), i = 1..L (2L + 1 points), with the scaled
///     unscented weights of unscentedWeights().
///  2. Each point gets its own full state: q_j = position problem with z_j (from the filter's
///     current q), q̇_j = velocity problem with ż_j, q̈_j = Lagrange–Baumgarte accelerations, then
///     one step of the filter's model (Lagrange–Baumgarte + trapezoidal on the independent
///     coordinates by default, as mbeDynFormulationLagrangeBaumgarte and integrate_one_timestep;
///     "integrator": "euler" for the demo variant) →
///     X_j⁻ = [z_j⁺; ż_j⁺]. The stepper keeps no state between calls, so one serves all points.
///  3. X⁻ = Σ w_m X_j⁻, P⁻ = Σ w_c (X_j⁻ − X⁻)(X_j⁻ − X⁻)ᵀ + Q_d (Van Loan of
///     transition_noise_zp, transition_noise_zpp, mbeEstimatorFilterBase).
///  4. If any channel has a reading: Y_j = h(q_j⁺, q̇_j⁺, q̈_j⁺) of the propagated points (not
///     redrawn), ȳ = Σ w_m Y_j, P_yy = Σ w_c (Y_j − ȳ)(Y_j − ȳ)ᵀ + Rn, P_xy = Σ w_c (X_j⁻ − X⁻)
///     (Y_j − ȳ)ᵀ, on the channels that have a finite reading only; K = P_xy P_yy⁻¹ (Cholesky
///     solve), X⁺ = X⁻ + K(y − ȳ), P⁺ = P⁻ − K P_yy Kᵀ (= P⁻ − P_xy Kᵀ), symmetrized.
///  5. q ← position problem at z⁺ (started from the propagated central point q₀⁺, the closest
///     consistent configuration), q̇ ← velocity problem with ż⁺, q̈ ← Lagrange–Baumgarte
///     accelerations (the UKF's own formulation).
/// Rn = diag(measurementStd²) (κσ, element-wise).
///
/// Weighted means are evaluated as X₀ + Σ_{j≥1} w_m (X_j − X₀), algebraically the reference's
/// Σ w_m X_j (the weights sum to 1) but without summing terms of size 10⁶·|X| that cancel.
///
/// Non-positive-definite covariance (reference: an error when any eigenvalue of P is ≤ 1e-12,
/// toolbox behaviour #30): at the start of each step P − min_eigenvalue·I is tested with a Cholesky
/// factorization (⇔ every eigenvalue of P > min_eigenvalue); if it fails, the step counts in
/// FilterHealth::notPositiveDefinite (unless the end-of-step check of the previous step already
/// counted this P) and throws NumericalError, so the run stops and is reported as diverged.
///
/// Parameters (JSON object, unknown keys rejected), defaults per model from the tuning table (docs/filters.md):
///   "init_var_z", "init_var_zp"           initial variances of z and ż (P0 = diag);
///   "transition_noise_zp",
///   "transition_noise_zpp"                PSDs qa, qb of the Van Loan plant noise (these four:
///                                         a number, or per DOF {"<DOF>": v, "default": v});
///   "init_var_zpp", "transition_noise_z"  accepted (shared NoiseParameters keys) but unused;
///   "alpha" (1e-3, > 0), "beta" (2), "kappa" (0, α²(L + κ) > 0)  unscented scaling;
///   "integrator" ("trapezoidal" | "euler" | "ali3p")  per-point integration of the filter
///                                         model; "ali3p": one ALI3-P step per point from its
///                                         consistent q̈ (for stiff models such as the vehicle,
///                                         where the trapezoidal fixed point does not converge),
///                                         with "penalty" (1e9, its α; refused otherwise);
///   "baumgarte_epsilon" (1), "baumgarte_omega" (10 rad/s)  Lagrange–Baumgarte stabilization;
///   "trapezoidal_tolerance" (1e-10 on ‖Δq‖₂), "trapezoidal_max_iterations" (100)  fixed-point
///                                         iteration (read but unused with "euler");
///   "min_eigenvalue" (1e-12, ≥ 0)         the positive-definiteness threshold above.
/// Health: updates, skipped non-finite channels, non-positive-definite covariances (see above,
/// plus P_yy failing its Cholesky: update skipped), trapezoidal steps and position problems that
/// hit their iteration limit (nonConvergedIterations, per sigma point).
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "kalman_update.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/filter_base.hpp"
#include "mbobs/kinematics.hpp"
#include "noise_parameters.hpp"

namespace mbobs::filters {

/// Scaled unscented transform constants for dimension L (as mbeEstimatorUKF): with
/// c = α²(L + κ) = L + λ, λ = c − L, γ = √c, w_m0 = λ/c, w_c0 = w_m0 + 1 − α² + β, w_i = 1/(2c)
/// for the other 2L points.
struct UnscentedWeights {
  double lambda = 0.0;
  double gamma = 0.0;
  double mean0 = 0.0;
  double covariance0 = 0.0;
  double others = 0.0;
};
UnscentedWeights unscentedWeights(int dimension, double alpha, double beta, double kappa);

/// UKF's options (the keys above): defaults, strict reading and the checks in one place,
/// written back for the manifest.
struct UkfOptions {
  enum class Integrator { trapezoidal, euler, ali3p };
  NoiseParameters noise;
  double alpha = 1e-3, beta = 2.0, kappa = 0.0;
  Integrator integrator = Integrator::trapezoidal;
  double penalty = Ali3pOptions{}.penalty;  ///< ALI3-P's α, with the ali3p integrator only
  BaumgarteOptions baumgarte;
  TrapezoidalOptions trapezoidal;
  double minEigenvalue = 1e-12;
  /// Throws InputError naming `location` and the key; `dofs` = f (the state has L = 2f).
  static UkfOptions read(const nlohmann::json& parameters, const std::string& location,
                         const NoiseParameters& noiseDefaults, int dofs);
  nlohmann::json resolved() const;
};

class Ukf final : public FilterBase {
public:
  std::string name() const override { return "UKF"; }
  /// The noise keys this filter reads (mbobs tune).
  std::vector<TunableParameter> tunableParameters() const override { return NoiseParameters::tunable(NoiseParameters::dofStateKeys()); }
  void initialize(const FilterSetup& setup) override;
  void step(const Measurement& measurement) override;
  Eigen::VectorXd lastInnovation() const override { return nu_.head(applied_); }
  double lastNis() const override { return nis_; }
  const UnscentedWeights& weights() const { return weights_; }

private:
  void drawSigmaPoints();
  void propagateSigmaPoints();
  void update(const Measurement& measurement);
  void throwNotPositiveDefinite();

  double minEigenvalue_ = 1e-12;
  UnscentedWeights weights_;
  std::vector<State> points_;  ///< full state of each sigma point
  std::unique_ptr<TimeStepper> stepper_;
  bool resetPerPoint_ = false;  // "integrator": "ali3p": stepper_ reset before each point's step
  std::unique_ptr<Kinematics> kinematics_;
  Eigen::MatrixXd Qd_, chol_, scratch_;
  Eigen::MatrixXd sigma_, propagated_, dev_, weighted_;     // L × (2L + 1)
  Eigen::MatrixXd measured_, measuredDev_;                  // p × (2L + 1)
  Eigen::MatrixXd dY_, dYw_;                                // p × (2L + 1), first k rows used
  Eigen::MatrixXd Pyy_, Pxy_, Kt_;                          // p×p, L×p, p×L
  Eigen::VectorXd wm_, wc_, x_, meanY_, fullInnovation_, whitened_, nu_, rn_, variance_, dx_;
  Eigen::Index applied_ = 0;
  double nis_ = std::numeric_limits<double>::quiet_NaN();
  bool lastCheckFailed_ = false;
};

}  // namespace mbobs::filters

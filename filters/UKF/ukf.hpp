#pragma once
/// UKF: the unscented Kalman filter on the independent coordinates (the toolbox's
/// mbeEstimatorUKF; Sanjurjo et al., "Accuracy and efficiency comparison of various nonlinear
/// Kalman filters applied to multibody models", Nonlinear Dyn. 88 (2017)).
///
/// The sigma-point filter of sigma_point_filter.hpp (its steps, means and the positive-
/// definiteness check) with the symmetric set of the scaled unscented transform: 2L + 1 points
/// X₀ = X, X₂ᵢ₋₁ = X + γ·S(:, i), X₂ᵢ = X − γ·S(:, i) (SymmetricSigmaPoints), and one stepper and
/// kinematics workspace for every point, as mbeEstimatorUKF.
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
#include "sigma_point_filter.hpp"

namespace mbobs::filters {

/// UKF's options (the keys above): the shared ones of SigmaPointOptions and the unscented
/// scaling, read strictly and checked in one place, written back for the manifest.
struct UkfOptions {
  SigmaPointOptions common;
  double alpha = 1e-3, beta = 2.0, kappa = 0.0;
  /// Throws InputError naming `location` and the key; the state has L = 2 × the DOFs of
  /// `model` not excluded.
  static UkfOptions read(const nlohmann::json& parameters, const std::string& location,
                         const NoiseParameters& noiseDefaults, const Model& model);
  nlohmann::json resolved() const;
};

class Ukf final : public SigmaPointFilter {
public:
  std::string name() const override { return "UKF"; }
  /// The noise keys this filter reads (mbobs tune).
  std::vector<TunableParameter> tunableParameters() const override { return NoiseParameters::tunable(NoiseParameters::dofStateKeys()); }

private:
  Configuration configure(const FilterSetup& setup) override;
};

}  // namespace mbobs::filters

#pragma once
/// DEKF: the discrete extended Kalman filter on the independent coordinates with a
/// forward-Euler transition (the toolbox's mbeEstimatorDEKF; Sanjurjo et al., "Accuracy and
/// efficiency comparison of various nonlinear Kalman filters applied to multibody models",
/// Nonlinear Dyn. 88 (2017)).
///
/// State X = [z; ż] (2f); the full multibody state (q, q̇, q̈) follows from it by the position
/// and velocity problems and the matrix-R accelerations of the filter's model. One step:
///  1. P⁻ = F P Fᵀ + Q_d with the constant F = [I Δt·I; 0 I] (the transition Jacobian ignores
///     ∂z̈/∂(z, ż)) and Q_d the Van Loan discretisation of (transition_noise_zp,
///     transition_noise_zpp) (mbeEstimatorFilterBase);
///  2. X⁻ = [z + Δt·ż; ż + Δt·z̈] with z̈ of the previous estimate;
///  3. if any channel has a reading: the sensors are evaluated at X⁻ (the reference's
///     eval_sensors_at_X_less = 1): q ← position problem at z⁻ (from the previous q),
///     q̇ ← velocity problem with ż⁻, q̈ ← matrix-R accelerations; H = [∂h/∂z, ∂h/∂ż] there
///     (sensors_jacob_indep); the discrete update K = P⁻Hᵀ(HP⁻Hᵀ + Rn)⁻¹, X⁺ = X⁻ + K(y − h),
///     P = (I − KH)P⁻ on the channels that have a reading (KalmanUpdate: Cholesky, symmetrized);
///     otherwise X⁺ = X⁻, P = P⁻;
///  4. q ← position problem at z⁺ (from the current q), q̇ ← velocity problem with ż⁺,
///     q̈ ← matrix-R accelerations (the reference's post_iter_accel_solver).
/// Rn = diag(measurementStd²) (κσ, element-wise).
///
/// Parameters (JSON object, unknown keys rejected), defaults per model from the tuning table (docs/filters.md):
///   "init_var_z", "init_var_zp"      initial variances of z and ż (P0 = diag);
///   "transition_noise_zp",
///   "transition_noise_zpp"           PSDs qa, qb of the Van Loan plant noise (these four:
///                                    a number, or per DOF {"<DOF>": v, "default": v});
///   "init_var_zpp", "transition_noise_z"  accepted (shared NoiseParameters keys) but unused.
/// Health: updates, skipped non-finite channels, covariances failing a Cholesky test after the
/// step, position problems that hit their iteration limit (nonConvergedIterations).
#include <memory>

#include "kalman_update.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/filter_base.hpp"
#include "mbobs/kinematic_derivatives.hpp"
#include "mbobs/kinematics.hpp"
#include "noise_parameters.hpp"

namespace mbobs::filters {

class Dekf final : public FilterBase {
public:
  std::string name() const override { return "DEKF"; }
  /// The noise keys this filter reads (mbobs tune).
  std::vector<TunableParameter> tunableParameters() const override { return NoiseParameters::tunable(NoiseParameters::dofStateKeys()); }
  void initialize(const FilterSetup& setup) override;
  void step(const Measurement& measurement) override;
  Eigen::VectorXd lastInnovation() const override;
  double lastNis() const override {
    return updatedThisStep_ ? update_->nis() : std::numeric_limits<double>::quiet_NaN();
  }

private:
  /// Position problem at the current independent entries of state_.q, velocity problem with
  /// `zp`, matrix-R accelerations at state_.t.
  void completeState(ConstVectorRef zp);

  std::unique_ptr<AccelerationSolver> accelerations_;
  std::unique_ptr<Kinematics> kinematics_;
  std::unique_ptr<KinematicDerivatives> derivatives_;
  std::unique_ptr<KalmanUpdate> update_;
  Eigen::MatrixXd F_, Qd_, H_, hzpp_, hq_, hqp_, hqpp_, scratch_;
  Eigen::VectorXd variance_, predicted_, innovation_, dx_, x_;
  bool updatedThisStep_ = false;
};

}  // namespace mbobs::filters

#pragma once
/// SCKF: the smoothly constrained Kalman filter on the full multibody state (the toolbox's
/// mbeEstimatorSCKF; De Geeter et al., "A smoothly constrained Kalman filter", IEEE TPAMI 19
/// (1997); compared in Sanjurjo et al., Nonlinear Dyn. 88 (2017)).
///
/// State X = [q; q̇] in all n coordinates (2n), so the covariance is 2n×2n and the DOFs sit at
/// the independent indices (layout()). One step, from the previous estimate (q, q̇, q̈, P):
///  1.–2. P⁻ = F P Fᵀ + Q(q) with the plant noise in full coordinates of FullStateNoise
///     (full_state_noise.hpp, shared with DIEKFpm: Q = diag(C11, C22), C11 = v·I except row and
///     column of DOF i = R(:,i)·Qs_z,i, v = dependent_noise_variance, 1 in the reference; see
///     below), F = [I ΔtI; 0 I]; forward-Euler prediction X⁻ = [q + Δt q̇; q̇ + Δt q̈].
///  3. If readings are available: the discrete update with H = [h_q h_q̇] at (q⁻, q̇⁻, q̈ of the
///     previous step) on the available channels (KalmanUpdate), Rn = diag((κσ)²).
///  4. The constraints r = [Φ(q) − b(t); Φq q̇ − ḃ(t)] as measurements of 0 with D = [Φq 0; (Φq q̇)_q Φq] and a
///     fictitious noise ξ = α·D P Dᵀ that decays by e^(−β) per iteration: while ‖r‖ >
///     constraint_tolerance and fewer than max_constraint_iterations:
///       K = P Dᵀ (D P Dᵀ + ξ)⁻¹ (Cholesky), X ← X − K r, P ← (I − K D) P, ξ ← e^(−β) ξ,
///     re-evaluating q̈ (matrix R), D and r at the new X. (Φq q̇)_q is
///     Model::constraintVelocityJacobian, so the five-bar's "reference_phiq_times_qp_q_bug" model
///     parameter reaches this filter. The estimate is X after the loop (not projected further:
///     the constraints hold to ‖r‖ ≤ tolerance); q̈ = matrix-R accelerations at it.
///
/// Plant noise on the dependent coordinates — a decision (toolbox behaviour #21). The
/// reference leaves 1 m² (and 1 (m/s)²) per step on the diagonal of every dependent coordinate:
/// its DOF rows and columns are those of the tangent-space matrix R·diag(Qs)·Rᵀ, so it looks like
/// an unfinished R·diag(Qs)·Rᵀ. That completion ("dependent_noise": "tangent") was implemented
/// and tried: it diverges on every tested case (four-bar coupler gyro, five-bar crank encoders,
/// both filters). The reason is structural: F ignores the dynamics and the curvature of the
/// manifold, so F P Fᵀ is not tangent to the constraints at the new point, and the (nearly)
/// perfect constraint measurements then remove whole directions of the DOF covariance every
/// step (on the four-bar the z standard deviation fell from 0.087 to 1e-5 rad in 80 steps while
/// the error stayed about 0.2 rad; the run diverged at step 158). Independent noise on the
/// dependent coordinates absorbs that inconsistency; with it the DOF variance stays close to the
/// 2f-state DEKF's. The identity is therefore kept as the default (it is also what produced
/// the reference numbers), with its size exposed as "dependent_noise_variance".
/// Caveat measured here: with v = 1 the SCKF loses track in about 45 % of the noise realisations of
/// the four-bar coupler-gyro case (9 of seeds 1..20, including the protocol's seed 10): it becomes
/// overconfident in θ, and where ∂ω_coupler/∂θ̇ crosses zero (the gyro says nothing about θ̇)
/// its single linearisation at the prediction picks the wrong sign and θ̇ flips. The runs that
/// keep track match the toolbox's demo_run_observer_offline.m under GNU Octave (z 0.038,
/// ż 0.065, z̈ 0.46 vs 0.040, 0.070, 0.48). With
/// "dependent_noise_variance": 0.3 all 20 seeds keep track (z 0.039, ż 0.053, z̈ 0.46): the
/// documented working set. DIEKFpm (same noise, iterated joint update) does not show the flip.
///
/// Driving constraints Φ(q) = b(t) (a car's steering; the reference has none): r carries b and ḃ
/// at the step's time t⁺ (ConstraintResiduals), D is unchanged (Φq does not depend on t), and
/// the matrix-R q̈ solves Φq q̈ = b̈ − Φ̇q q̇. With b ≡ 0 the filter is the reference's.
///
/// Parameters (JSON object; unknown keys are rejected):
///  - the NoiseParameters keys: init_var_z (P0 of every position coordinate, points included, as
///    the reference), init_var_zp (P0 of every velocity), transition_noise_zp,
///    transition_noise_zpp (the Van Loan seed); init_var_zpp and transition_noise_z are accepted
///    and unused. Defaults per model: the tuning table (docs/filters.md; five-bar:
///    transition_noise_zpp = 15.27).
///  - "dependent_noise" ("diagonal" | "tangent", "diagonal") and "dependent_noise_variance"
///    (≥ 0, 1): the plant noise on the dependent coordinates (full_state_noise.hpp; "tangent" is
///    kept for study only: it diverges, see above).
///  - "constraint_tolerance" (> 0, 1e-3): on ‖r‖₂ (MAX_ERR).
///  - "max_constraint_iterations" (≥ 1, 5): MAX_ITERS; a step that ends with ‖r‖ above the
///    tolerance counts one FilterHealth::nonConvergedIterations (the reference warns).
///  - "constraint_noise_ratio" (> 0, 0.1): α of ξ = α·D P Dᵀ.
///  - "constraint_noise_decay" (≥ 0, 10): β of ξ ← e^(−β)·ξ.
#include <memory>

#include "kalman_update.hpp"
#include "mbobs/dynamics.hpp"
#include "constraint_residuals.hpp"
#include "full_state_noise.hpp"
#include "full_state_options.hpp"
#include "mbobs/filter_base.hpp"
#include "noise_parameters.hpp"

namespace mbobs::filters {

class Sckf final : public FilterBase {
public:
  std::string name() const override { return "SCKF"; }
  /// The noise keys this filter reads (mbobs tune).
  std::vector<TunableParameter> tunableParameters() const override { return FullStateOptions::tunable(); }
  void initialize(const FilterSetup& setup) override;
  void step(const Measurement& measurement) override;
  double lastNis() const override {
    return appliedLastStep_ ? update_->nis() : std::numeric_limits<double>::quiet_NaN();
  }
  Eigen::VectorXd lastInnovation() const override {
    return appliedLastStep_ ? Eigen::VectorXd(update_->appliedInnovation()) : Eigen::VectorXd();
  }

private:
  void evaluateConstraints();

  FullStateOptions options_;  // constraint_tolerance, max_constraint_iterations, constraint_noise_*
  bool appliedLastStep_ = false;  // whether the last step applied any reading
  FullStateNoise plantNoise_;
  ConstraintResiduals residuals_;  // [Φ − b; Φq q̇ − ḃ] at the step's time
  std::unique_ptr<Model> independentRows_;  ///< the model without its redundant rows, if it has any
  std::unique_ptr<AccelerationSolver> accelerations_;
  std::unique_ptr<KalmanUpdate> update_;
  Eigen::MatrixXd H_, hqpp_, D_, DP_, S_, xi_, Kt_, scratch_;
  Eigen::VectorXd variance_, predicted_, innovation_, dx_, r_;
};

}  // namespace mbobs::filters

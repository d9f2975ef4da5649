#pragma once
/// DIEKFpm: the discrete iterated EKF with the constraints as perfect measurements on the full
/// multibody state (the toolbox's mbeEstimatorDIEKF_pm; Sanjurjo et al., "Accuracy and
/// efficiency comparison of various nonlinear Kalman filters applied to multibody models",
/// Nonlinear Dyn. 88 (2017)).
///
/// State X = [q; q̇] in all n coordinates (2n); the DOFs sit at the independent indices
/// (layout()). One step, from the previous estimate (q, q̇, q̈, P):
///  1. P⁻ = F P Fᵀ + Q(q) with F = [I ΔtI; 0 I] and the plant noise in full coordinates of
///     FullStateNoise (full_state_noise.hpp), the same code as SCKF's: Q = diag(C11, C22), C11 =
///     v·I except row and column of DOF i = R(:,i)·Qs_z,i, v = dependent_noise_variance (1 in the
///     reference; see below); X⁻ = [q + Δt q̇; q̇ + Δt q̈].
///  2. Iterated EKF on the stacked measurement [y; 0] = [h(q, q̇, q̈); c(q, q̇)] + noise, where
///     c = [Φ(q) − b(t); Φq q̇ − ḃ(t)] are the constraints, H = [h_q h_q̇; Φq 0; (Φq q̇)_q Φq]
///     and the noise covariance is diag(Rn, p·e^(−d·k)·I_2m) at iteration k = 1, 2, ... ("perfect
///     measurements": a fictitious constraint variance p that decays). Starting from X = X⁻,
///     repeat while ‖c(X)‖ > constraint_tolerance and k < max_iterations:
///       q̈ ← matrix R at X;  K = P⁻Hᵀ(H P⁻ Hᵀ + cov_k)⁻¹ (Cholesky);
///       X ← X⁻ + K·([y; 0] − [h; c] − H·(X⁻ − X))
///     with h, c, H at the previous iterate X (the Gauss–Newton form of the iterated EKF). ‖c‖ is
///     taken before the update, so the loop ends one update after it first drops below the
///     tolerance (as the reference). Only the available reading channels enter h, H and Rn; with
///     none, only the constraint rows do.
///  3. P = (I − K H) P⁻ with the last K and H (symmetrized); q̈ = matrix-R accelerations at X.
/// (Φq q̇)_q is Model::constraintVelocityJacobian, so the five-bar's
/// "reference_phiq_times_qp_q_bug" model parameter reaches this filter.
///
/// Plant noise on the dependent coordinates — a decision (as SCKF, toolbox behaviour #21). The
/// reference leaves 1 m² (and 1 (m/s)²) per step on the diagonal of every dependent coordinate;
/// its DOF rows and columns are those of R·diag(Qs)·Rᵀ, so it looks like an unfinished
/// tangent-space matrix. That completion ("dependent_noise": "tangent") was implemented and
/// tried: it diverges on every tested case. F ignores the dynamics and the curvature of the
/// manifold, so F P Fᵀ is not tangent to the constraints at the new point, and the perfect
/// constraint measurements then remove whole directions of the DOF covariance every step (on the
/// four-bar the z variance fell from 7.6e-3 to 7e-7 in 80 steps, to 2.5e-8 when P0 was made
/// tangent too, a variant tried and dropped, while the error stayed 0.2 rad; the run diverged at
/// step 148). Independent noise on the dependent coordinates absorbs that inconsistency; with it
/// the z standard deviation follows the 2f-state DEKF's (0.0869 rad after 10 steps for both). So
/// the identity is the default (it is also what produced the reference numbers: four-bar coupler
/// gyro, seeds 1..5, z 0.0429 against 0.0425 for the toolbox under GNU Octave), and its size is
/// "dependent_noise_variance".
///
/// Driving constraints Φ(q) = b(t) (a car's steering; the reference has none): c carries b and ḃ
/// at the step's time t⁺ (ConstraintResiduals), H's constraint rows are unchanged (Φq does not
/// depend on t), and the matrix-R q̈ solves Φq q̈ = b̈ − Φ̇q q̇. With b ≡ 0 it is the reference.
///
/// Parameters (JSON object; unknown keys are rejected):
///  - the NoiseParameters keys: init_var_z (P0 of every position coordinate, points included, as
///    the reference), init_var_zp (P0 of every velocity), transition_noise_zp,
///    transition_noise_zpp (the Van Loan seed); init_var_zpp and transition_noise_z are accepted
///    and unused. Defaults per model: the tuning table (docs/filters.md).
///  - "dependent_noise" ("diagonal" | "tangent", "diagonal") and "dependent_noise_variance"
///    (≥ 0, 1): the plant noise on the dependent coordinates (full_state_noise.hpp; "tangent" is
///    kept for study only: it diverges, see above).
///  - "constraint_tolerance" (> 0, 1e-3): on ‖c‖₂ (MAX_ERR).
///  - "max_iterations" (≥ 1, 2000): MAX_IEKF_ITERS; a step that stops there with ‖c‖ above the
///    tolerance counts one FilterHealth::nonConvergedIterations.
///  - "perfect_measurement_variance" (> 0, 1e-3): p (PM_VAR).
///  - "perfect_measurement_decay" (≥ 0, 1): d of p·e^(−d·k) (the reference: e^(−k)).
#include <memory>
#include <vector>

#include "kalman_update.hpp"
#include "mbobs/dynamics.hpp"
#include "constraint_residuals.hpp"
#include "full_state_noise.hpp"
#include "full_state_options.hpp"
#include "mbobs/filter_base.hpp"
#include "noise_parameters.hpp"

namespace mbobs::filters {

class DiekfPm final : public FilterBase {
public:
  std::string name() const override { return "DIEKFpm"; }
  /// The noise keys this filter reads (mbobs tune).
  std::vector<TunableParameter> tunableParameters() const override { return FullStateOptions::tunable(); }
  void initialize(const FilterSetup& setup) override;
  void step(const Measurement& measurement) override;
  Eigen::VectorXd lastInnovation() const override { return innovation_.head(appliedChannels_); }

private:
  /// The rows of iteration `iteration` at the iterate: the k readings' H and ν, then the
  /// constraints' [Φq 0; (Φq q̇)_q Φq], −c and their decaying noise.
  void stackRows(int k, int iteration, const Measurement& measurement);
  /// P from the last gain of the iterations (none: P⁻).
  void updateCovariance(bool haveGain, int k, int rows);

  FullStateOptions options_;  // constraint_tolerance, max_iterations, perfect_measurement_*
  FullStateNoise plantNoise_;
  ConstraintResiduals residuals_;  // c = [Φ − b; Φq q̇ − ḃ] at the step's time
  std::unique_ptr<Model> independentRows_;  ///< the model without its redundant rows, if it has any
  std::unique_ptr<AccelerationSolver> accelerations_;
  std::vector<int> channels_;       // available channels of this step, in order
  int appliedChannels_ = 0;
  Eigen::MatrixXd Pm_, hq_, hqp_, hqpp_, H_, HP_, S_, Kt_, scratch_;
  Eigen::VectorXd Xm_, X_, dX_, v_, cov_, variance_, predicted_, fullInnovation_, innovation_, phi_, c_;
};

}  // namespace mbobs::filters

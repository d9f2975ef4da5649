#pragma once
/// DEKFprojections: the discrete EKF on the full multibody state [q; q̇] with forward-Euler
/// prediction, brought back onto the constraints after each update by weighted projections (the
/// toolbox's mbeEstimatorDEKFprojections; the projection of an estimate onto equality
/// constraints as in Sanjurjo et al., Mech. Syst. Signal Process. 2018 and Nonlinear Dyn. 2017).
///
/// State X = [q; q̇] (2n); the DOFs sit at the independent indices (layout()). One step from
/// (q, q̇, q̈, P):
///  1. P⁻ = F P Fᵀ + Q, F = [I ΔtI; 0 I], Q = diag(transition_noise_z·Δt·I_n,
///     transition_noise_zp·Δt·I_n) (this class's own reading of the noise parameters: per-step
///     variances times Δt, on every coordinate); X⁻ = [q + Δt q̇; q̇ + Δt q̈]; q̈ ← matrix-R
///     accelerations at X⁻.
///  2. With readings: the EKF update with the full-coordinate sensor Jacobians H = [h_q h_q̇] at
///     X⁻ (KalmanUpdate: K = P⁻Hᵀ(HP⁻Hᵀ + Rn)⁻¹, short-form covariance).
///  3. Projection onto the constraints ("projection"):
///     - "joint" (default): X ← X − P Dᵀ(D P Dᵀ)⁻¹ c(X) with c = [Φ(q); Φq q̇],
///       D = [Φq 0; (Φq q̇)_q Φq] at the current X and P fixed, repeated until ‖Φ(q)‖₂ ≤
///       projection_tolerance (at least once, so q̇ is projected too); then P ← P − P Dᵀ(D P Dᵀ)⁻¹D P
///       (the constraints as a perfect measurement of the whole state);
///     - "reference" (the toolbox's): q alone with the weight W = P_qq⁻¹ + h_qᵀ·w·h_q
///       (w = projection_sensor_weight, rows of the channels read), Σ = W⁻¹ by the matrix
///       inversion lemma; q ← q − ΣDᵀ(DΣDᵀ)⁻¹Φ(q), D = Φq(q), until ‖Φ‖₂ ≤ projection_tolerance;
///       P_qq ← Σ − ΣDᵀ(DΣDᵀ)⁻¹DΣ; then q̇ once with Σ_v = P_q̇q̇; the cross block is mapped by
///       the two projections (the reference does not say). Measured: it loses the four-bar with
///       the coupler gyro (RMSE z 5.6 rad, seed 1), whose reading reaches the DOF only through the
///       q–q̇ coupling that separate projections drop; the five-bar with crank encoders tracks.
///  4. q̈ ← matrix-R accelerations at the projected state.
/// Toolbox behaviours (docs/filters.md): the reference's projection loop has no iteration limit;
/// here "max_projection_iterations" bounds it and a step that reaches it counts one
/// FilterHealth::nonConvergedIterations. The reference fails at a step without readings (h_q
/// undefined); here such a step predicts and projects (W = P_qq⁻¹ in "reference"), and
/// "reference_fail_without_readings": true reproduces the failure as a NumericalError (the run is
/// reported diverged at that step). The reference adds 1e-4 to every entry of h_q in W;
/// "reference_jacobian_offset": true does the same ("reference" projection only).
/// Tuning: the demo gives this filter transition_noise_z = transition_noise_zp = 0, so Q = 0; the
/// projected covariance is then singular across the constraints and the filter diverges on both
/// linkages (measured). The class defaults (deg(1)², deg(50)²) track: the comparison studies and
/// the tests set them.
/// The covariance test of the health counters looks at the DOF block only: a projected P is
/// singular across the constraints by construction.
///
/// Parameters (JSON object; unknown keys rejected). Defaults per model from the tuning table:
///   init_var_z, init_var_zp             P0 = diag(init_var_z·I_n, init_var_zp·I_n)
///   transition_noise_z, transition_noise_zp   Q above; init_var_zpp, transition_noise_zpp unused
///   projection ("joint" | "reference"), projection_tolerance (1e-5, on ‖Φ‖₂ in the constraints'
///   units), max_projection_iterations (100, ≥ 1), projection_sensor_weight (1e3, ≥ 0),
///   reference_jacobian_offset (false), reference_fail_without_readings (false)
/// Driving constraints Φ(q) = b(t): Φ and Φq q̇ above stand for Φ(q) − b(t) and Φq q̇ − ḃ(t) at the
/// step's time (ConstraintResiduals; D is unchanged, Φq does not depend on t), and the matrix-R q̈
/// solves Φq q̈ = b̈ − Φ̇q q̇. Measurement gates (gate_chi2) are not supported.
#include <memory>

#include "constraint_residuals.hpp"
#include "kalman_update.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/filter_base.hpp"
#include "noise_parameters.hpp"

namespace mbobs::filters {

struct DekfProjectionsOptions {
  NoiseParameters noise;
  bool referenceProjection = false;      ///< "projection": "joint" (false) | "reference"
  double projectionTolerance = 1e-5;     ///< "projection_tolerance" (> 0)
  int maxProjectionIterations = 100;     ///< "max_projection_iterations" (≥ 1)
  double sensorWeight = 1e3;             ///< "projection_sensor_weight" (≥ 0)
  bool referenceJacobianOffset = false;  ///< "reference_jacobian_offset"
  bool referenceFailWithoutReadings = false;  ///< "reference_fail_without_readings"
  /// Throws InputError naming `location` and the key.
  static DekfProjectionsOptions read(const nlohmann::json& parameters, const std::string& location,
                                     const NoiseParameters& noiseDefaults);
  nlohmann::json resolved() const;
};

class DekfProjections final : public FilterBase {
public:
  std::string name() const override { return "DEKFprojections"; }
  void initialize(const FilterSetup& setup) override;
  void step(const Measurement& measurement) override;
  Eigen::VectorXd lastInnovation() const override;
  double lastNis() const override;
  /// Projection passes of the last step.
  int lastProjectionIterations() const { return lastIterations_; }

private:
  /// Σ of step 3 into sigma_ (rows of h_q of the channels with a finite reading).
  void projectionWeight(const Measurement& measurement);
  /// Steps 3 and 4 on state_.q, state_.qp and P_ (the reference's).
  void project();
  /// The joint projection of [q; q̇] with the whole P (the default).
  void projectJoint();
  /// Dj_ and c_ at state_: D = [Φq 0; (Φq q̇)_q Φq], c = [Φ; Φq q̇]. Returns ‖Φ‖₂.
  double jointConstraints();
  /// For the current D_ and a covariance S (n×n): gain_ = S Dᵀ (D S Dᵀ)⁻¹. False if D S Dᵀ is
  /// not positive definite.
  bool projectionGain(const Eigen::MatrixXd& S);

  DekfProjectionsOptions options_;
  std::unique_ptr<Model> independentRows_;  ///< the model without its redundant rows, if it has any
  std::unique_ptr<AccelerationSolver> accelerations_;
  ConstraintResiduals residuals_;  // [Φ − b; Φq q̇ − ḃ] at the step's time
  std::unique_ptr<KalmanUpdate> update_;
  bool updated_ = false;
  int lastIterations_ = 0;
  Eigen::MatrixXd F_, scratch_, H_, hq_, hqp_, hqpp_, rows_, rowsP_, small_, smallK_, sigma_, sigmaV_, D_,
      SD_, A_, gain_, Tq_, Tv_, block_, Dj_, PD_, Aj_, Gj_, dofP_, dofScratch_;
  Eigen::VectorXd Qd_, variance_, predicted_, innovation_, dx_, x_, phi_, y_, c_;
};

}  // namespace mbobs::filters

#pragma once
/// DIEKFacc: the discrete iterated EKF on [z; ż; z̈] of the independent coordinates with the
/// model's acceleration as a virtual sensor (the toolbox's mbeEstimatorDIEKFacc; the filter
/// family of Sanjurjo et al., "Accuracy and efficiency comparison of various nonlinear Kalman
/// filters applied to multibody models", Nonlinear Dyn. 88 (2017)).
///
/// State X = [z; ż; z̈] (3f); the full state (q, q̇, q̈) follows by the position, velocity and
/// acceleration problems. One step:
///  1. X⁻ = F X, P⁻ = F P Fᵀ + Q with F = [I ΔtI 0; 0 I ΔtI; 0 0 I] and Q =
///     diag(transition_noise_z·Δt, transition_noise_zp·Δt, transition_noise_zpp·Δt) per DOF.
///  2. Iterated EKF (Gauss–Newton form) from X₀ = X⁻ on the stacked measurement
///     [y; z̈_model(q, q̇)] against [h(q, q̇, q̈); z̈], where z̈_model is the matrix-R acceleration of
///     the filter's model at the iterate (a "virtual acceleration sensor" of standard deviation
///     acceleration_sensor_std per DOF), H = [dh/dz dh/dż dh/dz̈; 0 0 I] (sensors_jacob_indep):
///       X_{i+1} = X⁻ + K_i([y; z̈_model] − [h; z̈] − H_i(X⁻ − X_i)),  K_i = P⁻H_iᵀ(H_iP⁻H_iᵀ + Rn)⁻¹,
///     until ‖X_{i+1} − X_i‖₂ ≤ iteration_tolerance (at most max_iterations; reaching it counts one
///     FilterHealth::nonConvergedIterations). P = (I − K H)P⁻ with the last K, H.
///  3. Position, velocity and acceleration problems at X.
/// Only the channels with a finite reading enter. The reference runs step 2 only at steps with a
/// reading; "virtual_sensor_without_readings" (true) applies the virtual sensor alone at the
/// other steps, so that the model still drives a multirate run (false: the reference, X = X⁻).
/// The reference never sets its Innovation (toolbox behaviour #26): here lastInnovation() is
/// y − h(X⁻) of the channels read and lastNis() its νᵀS⁻¹ν with S the sensor block of
/// H₀P⁻H₀ᵀ + Rn, both at the prediction (the first iterate), so NIS can be checked.
///
/// Tuning (measured, reference protocol, seed 1): with the demo's values (transition_noise_z =
/// transition_noise_zp = 0) the virtual sensor pins z̈ to within σ of the model and nothing else
/// feeds uncertainty into z and ż: the four-bar with the coupler gyro tracks (RMSE z 0.052 rad),
/// the five-bar with crank encoders does not (0.37 rad, NEES 8e6); transition_noise_zp = 0.1
/// makes the five-bar track (0.0098 rad; tests/filters/diekf_acc_test.cpp), while the four-bar
/// loses track with it (3.0 rad). transition_noise_zpp has almost no effect (the virtual sensor
/// dominates it).
///
/// Parameters (JSON object; unknown keys rejected). Defaults per model: the tuning table.
///   init_var_z, init_var_zp, init_var_zpp           P0 (diagonal)
///   transition_noise_z, transition_noise_zp, transition_noise_zpp   Q above
///   acceleration_sensor_std (deg(1) = 0.0174533 rad/s²)   σ of the virtual sensor (> 0)
///   max_iterations (100), iteration_tolerance (1e-3, on ‖ΔX‖₂)
///   virtual_sensor_without_readings (true)
/// Driving constraints Φ(q) = b(t): the three problems of step 3 (and of each iterate) are solved
/// at the step's time, with b, ḃ and b̈ there (the matrix-R z̈_model too). Measurement gates are
/// not supported.
#include <memory>
#include <vector>

#include "kalman_update.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/filter_base.hpp"
#include "mbobs/kinematic_derivatives.hpp"
#include "noise_parameters.hpp"

namespace mbobs::filters {

struct DiekfAccOptions {
  NoiseParameters noise;
  double accelerationStd = 0.017453292519943295;  ///< "acceleration_sensor_std": deg(1)
  int maxIterations = 100;                         ///< "max_iterations" (≥ 1)
  double iterationTolerance = 1e-3;                ///< "iteration_tolerance" (> 0)
  bool virtualSensorWithoutReadings = true;        ///< "virtual_sensor_without_readings"
  /// Throws InputError naming `location` and the key.
  static DiekfAccOptions read(const nlohmann::json& parameters, const std::string& location,
                              const NoiseParameters& noiseDefaults);
  nlohmann::json resolved() const;
};

class DiekfAcc final : public FilterBase {
public:
  std::string name() const override { return "DIEKFacc"; }
  void initialize(const FilterSetup& setup) override;
  void step(const Measurement& measurement) override;
  Eigen::VectorXd lastInnovation() const override { return priorInnovation_.head(applied_); }
  double lastNis() const override { return nis_; }
  /// Iterations of the last step.
  int lastIterations() const { return lastIterations_; }

private:
  /// (q, q̇, q̈) of state_ from the DOF state x (position problem from the current q).
  void completeState(const Eigen::VectorXd& x);
  /// Rows of H and the residual v = [y; z̈_model] − [h; z̈] − H(X⁻ − X) at state_ for the k
  /// channels read (their indices in channels_).
  void linearise(const Measurement& measurement, int k);
  /// NIS of the sensor rows at the first iterate (S_ holds H P⁻ Hᵀ + Rn, v_ the residual).
  void recordPrior(int k);

  DiekfAccOptions options_;
  std::unique_ptr<AccelerationSolver> accelerations_;
  std::unique_ptr<KinematicDerivatives> derivatives_;
  std::vector<int> channels_;
  int applied_ = 0;
  int lastIterations_ = 0;
  double nis_ = 0.0;
  Eigen::MatrixXd F_, Pm_, scratch_, hq_, hqp_, hqpp_, hz_, hzp_, hzpp_, H_, HP_, S_, Kt_, Sy_;
  Eigen::VectorXd Qd_, X_, Xm_, Xi_, dX_, v_, cov_, variance_, predicted_, fullInnovation_, priorInnovation_,
      white_, qppModel_;
};

}  // namespace mbobs::filters

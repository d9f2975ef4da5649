#pragma once
/// BatchMRF: an offline estimate of the whole run, x = [z_t; ż_t; z̈_t] at every step t = 0..N,
/// by Gauss–Newton with a Levenberg–Marquardt damping that decays (the toolbox's
/// mbeEstimatorBatchMRF, a Markov-random-field smoother beside the filters of Sanjurjo et al.,
/// Nonlinear Dyn. 88 (2017)). A BatchEstimator (batch_estimator.hpp): it estimates in
/// estimateAll() and its steps replay the result.
///
/// Weighted least squares, each residual over its σ²:
///  - readings: h(q_t, q̇_t, q̈_t) − y_t at each step with readings (σ = κσ per channel), Jacobian
///    [dh/dz dh/dż dh/dz̈] (sensors_jacob_indep);
///  - dynamics: z̈_t − z̈_model(q_t, q̇_t) (matrix R), σ = sigma_acceleration; its Jacobian is the
///    identity on z̈_t alone (as the reference: the model term is not differentiated);
///  - trapezoidal integration between t and t + 1: z_{t+1} − z_t − Δt/2(ż_t + ż_{t+1})
///    (σ = sigma_position) and ż_{t+1} − ż_t − Δt/2(z̈_t + z̈_{t+1}) (σ = sigma_velocity);
///  - a prior z_0 − z_init on the initial position (σ = sigma_initial_position).
/// (q, q̇, q̈) of each step come from x by the position, velocity and acceleration problems.
/// Start ("initial_guess"): "DEKF" (default), the estimate of a DEKF (filters/DEKF, its defaults
/// for the model) run over the same readings; "uncorrected" (the reference), the filter model
/// simulated from the initial estimate (matrix R, trapezoidal). Iteration: Δx = −(JᵀLJ + λI)⁻¹JᵀLr, λ from initial_damping times damping_factor each
/// iteration, every step taken, until ‖Δx‖₂/(3f(N + 1)) ≤ tolerance or max_iterations (then counted in
/// FilterHealth::nonConvergedIterations). JᵀLJ is block tridiagonal (blocks 3f): Eigen's sparse
/// LDLᵀ with the pattern analysed once. Covariance of step t: the diagonal block of (JᵀLJ)⁻¹ at
/// the final x, by the block recursion D_0 = A_0, D_t = A_t − B_{t−1}ᵀD_{t−1}⁻¹B_{t−1},
/// Σ_N = D_N⁻¹, Σ_t = D_t⁻¹ + D_t⁻¹B_tΣ_{t+1}B_tᵀD_t⁻¹ (A diagonal, B upper blocks); layout
/// [z; ż; z̈].
///
/// Why DEKF by default (measured, reference protocol, 10 s): from the uncorrected model the
/// five-bar with crank encoders is reached (seed 1: RMSE z 0.0051 rad against errorEKF's 0.0074),
/// but not the four-bar with the coupler gyro: its uncorrected model turns the other way (7 rad
/// off) and 50 iterations end in another minimum at RMSE z 7.0 rad. From DEKF, seeds 1..5: four-bar
/// 0.0039–0.0043 rad (errorEKF 0.047–0.052 on the same runs), five-bar 0.0033–0.0036 (errorEKF
/// 0.0066–0.0074).
///
/// Parameters (JSON object; unknown keys rejected, the noise parameters of the filters included:
/// it has none, so the reference's demo bug of setting transition noise on it cannot arise):
///   sigma_acceleration (deg(200) rad/s²), sigma_position (deg(0.1) rad),
///   sigma_velocity (deg(0.5) rad/s), sigma_initial_position (deg(20) rad): all > 0;
///   max_iterations (50, ≥ 1), tolerance (1e-5, > 0), initial_damping (1e4, ≥ 0),
///   damping_factor (0.3, > 0), initial_guess ("DEKF" | "uncorrected").
/// Driving constraints Φ(q) = b(t): each node's problems are solved at its time t₀ + tΔt with
/// b, ḃ and b̈ there (the matrix-R z̈_model too). Gates are not supported.
#include <memory>
#include <vector>

#include <Eigen/SparseCore>
#include <Eigen/SparseCholesky>

#include "mbobs/batch_estimator.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/filter_base.hpp"
#include "mbobs/kinematic_derivatives.hpp"

namespace mbobs::filters {

struct BatchMrfOptions {
  double sigmaAcceleration = 3.4906585039886591;  ///< deg(200)
  double sigmaPosition = 1.7453292519943296e-3;   ///< deg(0.1)
  double sigmaVelocity = 8.7266462599716477e-3;   ///< deg(0.5)
  double sigmaInitialPosition = 0.3490658503988659;  ///< deg(20)
  int maxIterations = 50;
  double tolerance = 1e-5;
  double initialDamping = 1e4;
  double dampingFactor = 0.3;
  bool uncorrectedStart = false;  ///< "initial_guess": "DEKF" (false) | "uncorrected" (the reference)
  /// Throws InputError naming `location` and the key.
  static BatchMrfOptions read(const nlohmann::json& parameters, const std::string& location);
  nlohmann::json resolved() const;
};

class BatchMrf final : public FilterBase, public BatchEstimator {
public:
  std::string name() const override { return "BatchMRF"; }
  void initialize(const FilterSetup& setup) override;
  void estimateAll(const std::vector<Measurement>& readings) override;
  /// Replays the next step of the estimate (estimateAll first).
  void step(const Measurement& measurement) override;
  /// Iterations and final weighted cost ½rᵀLr of the last estimateAll().
  int iterations() const { return iterations_; }
  double cost() const { return cost_; }
  /// Residuals r, their weights L (1/σ²), Jacobian J, gradient JᵀLr and normal matrix JᵀLJ at x
  /// (node-major [z; ż; z̈] per step). Returns ½rᵀLr. Public for the tests.
  double linearise(const Eigen::VectorXd& x, const std::vector<Measurement>& readings);
  const Eigen::VectorXd& gradient() const { return g_; }
  /// The residual vector r (unweighted) at the last linearise(), in a fixed order.
  const Eigen::VectorXd& residuals() const { return r_; }
  /// The Jacobian J of residuals() (sparse), at the last linearise().
  const Eigen::SparseMatrix<double>& jacobian() const { return J_; }
  /// The initial guess of estimateAll() ("initial_guess"), node-major; fills the node states.
  Eigen::VectorXd initialGuess(const std::vector<Measurement>& readings);

private:
  /// (q, q̇, q̈) of node t from x into states_[t] (position problem from its previous q).
  void nodeState(const Eigen::VectorXd& x, std::size_t t);
  void solveNormalEquations(double lambda, Eigen::VectorXd& dx);
  void covarianceBlocks();

  /// x of the node states (states_ filled).
  Eigen::VectorXd nodeVector() const;

  BatchMrfOptions options_;
  FilterSetup setup_;  // for the DEKF of the initial guess
  std::unique_ptr<AccelerationSolver> accelerations_;
  std::unique_ptr<KinematicDerivatives> derivatives_;
  double initialTime_ = 0.0;  ///< s, the time of node 0
  Eigen::VectorXd zInit_, variance_, predicted_, innovation_, qppModel_;
  Eigen::MatrixXd hq_, hqp_, hqpp_, hz_, hzp_, hzpp_;
  std::vector<State> states_;
  std::vector<Eigen::MatrixXd> blocks_;
  Eigen::MatrixXd scratch_;
  Eigen::VectorXd g_, r_, w_;
  Eigen::SparseMatrix<double> J_, H_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
  bool analysed_ = false;
  std::size_t replayed_ = 0;
  int iterations_ = 0;
  double cost_ = 0.0;
};

}  // namespace mbobs::filters

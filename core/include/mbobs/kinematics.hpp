#pragma once
/// Kinematic problems of a constrained model (the toolbox's mbeKinematicsSolver): position by
/// Newton–Raphson on the dependent coordinates, velocity and acceleration from the independent
/// ones, and the matrices R (q̇ = R ż) and S (q̈ = R z̈ + S c, c = −Φ̇q q̇).
///
/// A Kinematics object is the mutable workspace of one model: create it once per run; no
/// member allocates after construction. setConfiguration(q) evaluates Φq and factorizes its
/// dependent block Φd (m×m, LU with partial pivoting); every later call until the next
/// setConfiguration uses that factorization. A model with redundant constraints (m > n − f,
/// Φq of rank n − f) has a rectangular Φd (m×(n−f), full column rank where the independent
/// coordinates are well chosen): it is factorized by Householder QR with column pivoting and
/// every solve is least squares (core/src/least_squares.hpp), exact for the velocity and
/// acceleration problems, Gauss–Newton for the position problem; S is then Φd⁺ and Sᵀ gives
/// the minimum-norm solution. That path is dense only. For a model with driving constraints
/// Φ(q) = b(t), setTime(t) selects the instant the position, velocity and acceleration
/// problems refer to (t = 0 until set).
#include <memory>

#include <Eigen/Core>

#include "mbobs/linear_solver.hpp"
#include "mbobs/model.hpp"

namespace mbobs {

struct PositionSolverOptions {
  double tolerance = 1e-13;  ///< on ‖Φ‖₂ (units of the constraints, here m²)
  int maxIterations = 1000;
  /// Factorization of Φd: dense LU with partial pivoting, or on the sparse path KLU on the
  /// model's Jacobian pattern (a symbolic analysis once, numeric refactorizations after; see
  /// core/src/sparse_lu.hpp). Automatic: sparse for a model with a sparse structure and at least
  /// kSparseCoordinateThreshold coordinates.
  LinearSolverChoice linearSolver = LinearSolverChoice::automatic;
};

struct PositionSolveReport {
  double residualNorm = 0.0;  ///< ‖Φ‖₂ at the returned q
  int iterations = 0;
  bool converged = false;
};

class MBOBS_VISIBLE Kinematics {
public:
  explicit Kinematics(const Model& model, PositionSolverOptions options = {});
  ~Kinematics();
  Kinematics(const Kinematics&) = delete;
  Kinematics& operator=(const Kinematics&) = delete;

  const Model& model() const { return model_; }
  const PositionSolverOptions& options() const { return options_; }

  /// Newton–Raphson on the dependent entries of q (the independent ones are kept), starting
  /// from q as given. Does not throw on non-convergence: the report says so. Leaves the
  /// workspace at the returned q (as setConfiguration, or as factorizeAt with
  /// computeNullSpace = false, for callers that need only the velocity problem: f solves
  /// fewer). Throws NumericalError if Φd is singular.
  PositionSolveReport solvePosition(VectorRef q, bool computeNullSpace = true);

  /// The instant of the driving constraints b(t) (no effect on models without them).
  void setTime(double t);
  double time() const { return time_; }
  /// b(t), ḃ(t), b̈(t) at the current time (zero for models without driving constraints).
  const Eigen::VectorXd& drivingOffset() const { return b_; }
  const Eigen::VectorXd& drivingRate() const { return bDot_; }
  const Eigen::VectorXd& drivingAcceleration() const { return bDdot_; }

  /// Evaluate Φq(q), factorize Φd and compute R(q). Throws NumericalError if Φd is singular.
  void setConfiguration(ConstVectorRef q);
  /// As setConfiguration(q), with Φq (m×n) given instead of evaluated: one the caller already
  /// has at q, or close enough to it (TimeStepper::lastConstraintJacobian). On the sparse path
  /// it is ignored and Φq evaluated (its values live on the pattern there).
  void setConfiguration(ConstVectorRef q, const Eigen::MatrixXd& constraintJacobian);
  /// As setConfiguration but without computing R (which keeps its previous value): for callers
  /// that need only the velocity and acceleration problems and S at q (f solves fewer).
  void factorizeAt(ConstVectorRef q);

  /// The position problem by modified Newton with the current factorization (Φd of the last
  /// setConfiguration, factorizeAt or solvePosition, not refactorized): the dependent entries
  /// of q move by −Φd⁻¹(Φ(q) − b(t)) until ‖Φ(q) − b‖₂ ≤ tolerance (units of the
  /// constraints), at most maxIterations steps; the independent ones are kept. From a distance ε to the manifold with
  /// Φd's configuration O(ε') away, each step multiplies the residual by O(ε + ε'): for a
  /// filter's correction q + R δz with Φd at q, one step leaves O(|δz|³). The workspace stays at
  /// the configuration it had. Does not throw on non-convergence: the report says so.
  PositionSolveReport projectPosition(VectorRef q, double tolerance, int maxIterations);
  /// One step of projectPosition, taken unless ‖Φ(q) − b‖₂ ≤ tolerance already; returns that
  /// norm before the step. The residual after it is not evaluated: a caller that takes one step
  /// by design (a filter's correction) would pay a constraint evaluation for a number it drops.
  double projectPositionOnce(VectorRef q, double tolerance);

  /// q̇ with the given independent velocities ż (f) at the current configuration.
  void solveVelocity(ConstVectorRef zp, VectorRef qp);
  /// q̈ with the given z̈ (f) at the current configuration and velocities qp.
  void solveAcceleration(ConstVectorRef qp, ConstVectorRef zpp, VectorRef qpp);
  /// out = S·c (n): the dependent rows solve Φd·x = c, the independent rows are 0.
  void applyS(ConstVectorRef c, VectorRef out);
  /// out = Sᵀ·w (m): solves Φdᵀ·out = w(dependent).
  void applySTranspose(ConstVectorRef w, VectorRef out);
  /// out = S·C column by column (C has m rows).
  void applySToColumns(ConstMatrixRef c, MatrixRef out);

  /// R (n×f) at the current configuration: its columns span the null space of Φq,
  /// R(independent, :) = I.
  const Eigen::MatrixXd& R() const { return R_; }
  /// Φq (m×n) at the current configuration (on the sparse path assembled on first use).
  const Eigen::MatrixXd& constraintJacobian() const;
  /// Whether Φd is factorized on the sparse path.
  bool usesSparsePath() const;
  /// Sparse path: full factorizations with pivoting so far (the rest were refactorizations).
  long fullFactorizations() const;
  const Eigen::VectorXd& configuration() const { return q_; }

private:
  /// Newton on the dependent coordinates until ‖Φ − b‖₂ ≤ tolerance; Φd re-evaluated and
  /// refactorized at every iterate, or the current factorization kept (modified Newton).
  PositionSolveReport newtonPosition(VectorRef q, double tolerance, int maxIterations, bool refactorize);
  /// The dependent entries of q move by −Φd⁻¹ phi_ (Φ(q) − b; the current factorization).
  void newtonStep(VectorRef q);
  void factorize();
  void evaluateJacobian(ConstVectorRef q);
  void computeR();  ///< R from the current factorization
  /// out = Φd⁻¹ rhs with the current factorization (out may be rhs).
  void solveDependent(ConstVectorRef rhs, Eigen::VectorXd& out);
  /// block ← Φd⁻¹ block for `count` columns of m entries, stored contiguously.
  void solveDependentColumns(double* block, Eigen::Index count);
  const Model& model_;
  PositionSolverOptions options_;
  Eigen::VectorXd q_;
  Eigen::VectorXd phi_;
  mutable Eigen::MatrixXd phiq_;
  Eigen::MatrixXd phiIndependent_;
  Eigen::MatrixXd columns_;  ///< m×f: right-hand sides solved together (R, S's columns)
  Eigen::MatrixXd R_;
  Eigen::VectorXd rhs_;
  Eigen::VectorXd delta_;
  Eigen::VectorXd velocityTerm_;
  Eigen::VectorXd b_, bDot_, bDdot_;
  double time_ = 0.0;
  struct Factorization;
  std::unique_ptr<Factorization> lu_;
};

}  // namespace mbobs

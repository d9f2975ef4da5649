#pragma once
/// CEKF: continuous-time EKF on the independent coordinates, filtered ODE discretised with the
/// trapezoidal rule and solved by Newton iterations, matrix-R dynamics inside (mbeEstimatorCEKF;
/// Cuadrado et al., "Performance of Kalman filters in multibody dynamics with application to
/// vehicle simulation", and the MBDE comparison, Sanjurjo et al., Nonlinear Dyn. 88 (2017)).
///
/// State X = [z; ż] (2f, absolute), Ẋ = [ż; z̈]. One step from (q, q̇, q̈, P):
///  1. Linearisation at the previous estimate: R = R(q), G_i = ∂R(:,i)/∂q, Ṙ(:,i) = G_i q̇,
///     M̄ = RᵀMR, F21 = −M̄⁻¹Rᵀ(2A) with A(:,i) = M G_i R(:,i) z̈_i (see f21_exact_coupling),
///     F22 = −M̄⁻¹Rᵀ(MṘ + CR), F = [0 I; F21 F22].
///  2. Riccati by one explicit-Euler step: P⁺ = P + Δt(FP + PFᵀ + Qc − PHᵀRn⁻¹HP) (the last
///     term only with readings, H = [dh/dz, dh/dż] at the previous estimate), symmetrized.
///  3. Predictor X⁺ = X + ΔtẊ, then the position problem, q̇⁺ = R⁺ż⁺ and the matrix-R z̈⁺.
///  4. Gain K = P⁺HᵀRn⁻¹ (continuous-time gain), H and ŷ at (q⁺, q̇⁺, q̈ of the previous step);
///     fixed for the rest of the step.
///  5.–6. Newton on the trapezoidal residual of Ẋ = f(X) + K(y − h(X)):
///     g = [Ẋ⁺_z − ż⁺ + K1ν; M̄Ẋ⁺_ż − Q̄ + M̄K2ν], ν = ŷ − y, Jacobian
///     [2/Δt·I, −I; 0, R⁺ᵀMṘ + 2/Δt·M̄] + [K1H_z, K1H_ż; M̄K2H_z, M̄K2H_ż], until ‖g‖₂ ≤ tolerance;
///     Ẋ⁺ = 2/Δt(X⁺ − X) − Ẋ after each update.
///  7. Output: z̈ = M̄⁻¹Q̄ (the model acceleration, without the Kalman term), position, velocity
///     and acceleration problems.
/// Reference details reproduced because they define the CEKF numbers (toolbox behaviour #4):
/// G_i stay at the previous estimate during the Newton loop; forces Q are evaluated once after the
/// predictor and kept; Sc inside the loop uses the previous iterate's q̇; H and ŷ use the
/// previous step's q̈; the gain is not recomputed inside the loop; the output z̈ excludes the
/// K2ν term; plant noise is used as a continuous PSD, never discretised; Rn = diag((κσ)²) is
/// used as a continuous measurement PSD too.
///
/// Driving constraints Φ(q) = b(t) (a car's steering; the reference has none) and a mass matrix
/// M(q) (the car's). The step's kinematic problems are at t⁺ = t + Δt: Φ(q⁺) = b(t⁺); Φq q̇ = ḃ
/// splits q̇ = R ż + S ḃ (S ḃ: Φd⁻¹ḃ on the dependent rows, 0 on the DOFs, the particular part,
/// since Φq R = 0 and Φq S = I); Φq q̈ = b̈ − Φ̇q q̇ gives q̈ = R z̈ + S c with c = b̈ − Φ̇q q̇, so
/// M̄ z̈ = Rᵀ(Q − M S c) keeps its form with that c. Φq does not depend on t, so R, G_i, Ṙ = Σ G_i q̇
/// and F keep their expressions; F, like the reference's, leaves out ∂(S c)/∂z, and here also
/// ∂(S ḃ)/∂z and ∂M/∂q (M is evaluated at each configuration, F and the Newton matrix treat it
/// as locally constant). With b ≡ 0 and constant M every number is the reference's.
///
/// Readings: only the channels with a reading (and a finite value) enter H, K and ν; with no
/// reading K = 0 and the loop solves the trapezoidal step of the bare model. (The reference keeps
/// K·H of every channel in the Newton Jacobian at a step without readings while ν = 0: that only
/// changes the Newton path, not the solution, to within the tolerance.) ∂R(:,i)/∂q comes from the
/// model's Φq,k for every model, so the reference five-bar jacob_Rq slip (LA1 for L3B, toolbox
/// behaviour #2) is not reproduced; it is invisible unless the two crank lengths differ.
///
/// Tuning notes (toolbox behaviour #33: the values of demo_run_observer_offline.m fail on the
/// five-bar in the toolbox itself, under GNU Octave). The explicit-Euler Riccati step is only
/// stable while Δt·λmax(PHᵀRn⁻¹H) ≲ 2; precise
/// gyros (σ ≈ 1e-3 rad/s) with the five-bar demo init_var_zp = 1.3e-3 violate it at step 1, and
/// any gap between readings lets P grow by Δt·Qc per step until the next reading overshoots.
/// Working sets found for the reference protocol (tests/filters/cekf_test.cpp):
///   five-bar, crank encoders:  init_var_z = init_var_zp = deg(5)², transition_noise_zpp = 100
///   five-bar, coupler gyros:   init_var_z = deg(5)², init_var_zp = 1e-4 (demo z̈ PSD kept), or
///                              transition_noise_zpp = 1 with riccati_substeps = 10
///   multirate readings:        riccati_substeps ≈ 20
///
/// Parameters (JSON object; unknown keys are rejected). Defaults per model from the tuning table (docs/filters.md):
///   init_var_z, init_var_zp      initial variances of z and ż (P0 diagonal)
///   transition_noise_zp          continuous PSD on ż (Qc upper block)
///   transition_noise_zpp         continuous PSD on z̈ (Qc lower block)
///   init_var_zpp, transition_noise_z   accepted for uniformity with the other filters, unused
///   tolerance (1e-5)             on ‖g‖₂ of the Newton iteration
///   max_iterations (1000)        Newton iterations per step (hitting it is counted)
///   riccati_substeps (1)         the Riccati step 2 is split into this many explicit-Euler
///                                substeps of Δt/N with F, H, Qc frozen; 1 = the reference. Values
///                                > 1 remove the explicit-Euler overshoot that makes P indefinite
///                                when Δt·λmax(PHᵀRn⁻¹H) ≳ 2 (five-bar, behaviour #33)
///   f21_exact_coupling (false)   false: the reference F21, which keeps only the DOF-diagonal
///                                terms ∂R_i/∂z_i z̈_i of ∂(Rz̈)/∂z; true: F21 = −M̄⁻¹(∂M̄/∂z_j)z̈
///                                column by column, ∂M̄/∂z_j = R_{z,j}ᵀMR + RᵀMR_{z,j} with
///                                R_{z,j}(:,i) = G_i R(:,j), the term the reference's 2RᵀA equals
///                                exactly when f = 1 (one DOF: equal up to round-off)
///   reference_innovation_sign (false)  lastInnovation() is y − ŷ (the Filter interface); true
///                                returns ŷ − y, the sign of the reference's stored Innovation.
///                                Only the reported innovation changes, never the estimate.
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "kalman_update.hpp"
#include "mbobs/filter_base.hpp"
#include "mbobs/kinematic_derivatives.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/parameters.hpp"
#include "noise_parameters.hpp"

namespace mbobs::filters {

/// CEKF's options (the keys above): defaults, strict reading, written back for the manifest.
struct CekfOptions {
  NoiseParameters noise;
  double tolerance = 1e-5;     ///< "tolerance" (> 0), on ‖g‖₂
  int maxIterations = 1000;    ///< "max_iterations" (≥ 1)
  int riccatiSubsteps = 1;     ///< "riccati_substeps" (≥ 1)
  bool exactCoupling = false;  ///< "f21_exact_coupling"
  bool referenceInnovationSign = false;  ///< "reference_innovation_sign"
  /// Throws InputError naming `location` and the key.
  static CekfOptions read(const nlohmann::json& parameters, const std::string& location,
                          const NoiseParameters& noiseDefaults, const CekfOptions& defaults,
                          ParameterList declaration);
  nlohmann::json resolved() const;
};

/// CEKF_TR (cekf_tr.hpp) derives from it and changes the Newton iteration through the two
/// protected hooks; CEKF's own steps never depend on them.
class Cekf : public FilterBase {
public:
  std::string name() const override { return "CEKF"; }
  /// The noise keys this filter reads (mbobs tune).
  std::vector<TunableParameter> tunableParameters() const override { return NoiseParameters::tunable({"init_var_z", "init_var_zp", "transition_noise_zp", "transition_noise_zpp"}); }
  void initialize(const FilterSetup& setup) override;
  void step(const Measurement& measurement) override;
  Eigen::VectorXd lastInnovation() const override;
  /// Newton iterations of the last step (0 if the predictor already met the tolerance).
  int lastIterations() const { return lastIterations_; }

protected:
  /// Called at the start of Newton iteration `iteration` (1, 2, ...) of a step with k readings
  /// applied, before the Newton matrix (CEKF: nothing).
  virtual void refreshNewton(int /*iteration*/, int /*k*/, double /*tNext*/) {}
  /// The sensor rows H of the K·H term of the Newton matrix (CEKF: H at the iterate, evaluated
  /// unless `current` says Ha_ already holds it).
  virtual const Eigen::MatrixXd& newtonSensorJacobian(bool current);
  /// The defaults of the keys other than the noise parameters (CEKF: those of CekfOptions).
  virtual CekfOptions defaultOptions() const { return {}; }
  /// The parameter table read against (its defaults are defaultOptions()'s).
  virtual ParameterList declaredParameters() const;

  /// H (available rows, [dh/dz, dh/dż]) at (q, q̇, q̈) and time t (s) into Ha_.
  void evaluateJacobian(const Eigen::VectorXd& q, const Eigen::VectorXd& qp,
                        const Eigen::VectorXd& qpp, double t);
  /// ν = ŷ − y on the available channels at (q, q̇, q̈) into nu_.
  void evaluateInnovation(const Eigen::VectorXd& q, const Eigen::VectorXd& qp,
                          const Eigen::VectorXd& qpp, const Measurement& measurement);
  /// Transition matrix F at (q, q̇, t) with z̈ = zpp_ (needs deriv_'s kinematics at q; fills G_).
  void linearise(const Eigen::VectorXd& q, const Eigen::VectorXd& qp, double t);
  /// M̄, Sc and Q̄ at the configuration and time of kin_ and velocity qp (M(q) there when it
  /// is not constant); Q_ must hold Q already.
  void reducedDynamics(const Eigen::VectorXd& qp);
  /// q̇ = R ż + S ḃ (n) at the configuration and time of kin_ (S ḃ only with driving constraints).
  void matrixRVelocity(ConstVectorRef zp, Eigen::VectorXd& qp);
  /// g from Xn_, Xdn_, nu_ (K_, M̄ current).
  double residual();

  /// Sizes every workspace of step() for n coordinates, m constraints, f DOFs, p channels.
  void sizeWorkspace(int n, int m, int f, int p);
  // The stages of step() (the list above; stage 1 is linearise()).
  void loadPreviousEstimate();                      // X, Ẋ, z̈ from the previous estimate
  void integrateRiccati(int k);                     // 2: P⁺ into Pn_
  void predict(double tNext);                       // 3: Xn_, Xdn_, qn_, qpn_, Q_
  void fixGain(int k, const Measurement& measurement, double tNext);  // 4: K, ν (and H) at the predictor
  void solveTrapezoidal(int k, const Measurement& measurement, double tNext, bool jacobianCurrent);  // 5.–6.
  void assembleNewtonMatrix(int k, bool jacobianCurrent);  // J_ at the iterate
  void writeEstimate(double tNext);                 // 7

  double tolerance_ = 1e-5;
  int maxIterations_ = 1000;
  int riccatiSubsteps_ = 1;
  bool exactCoupling_ = false;
  bool referenceInnovationSign_ = false;
  bool driven_ = false;        // the model has driving constraints Φ(q) = b(t)
  bool constantMass_ = true;   // M evaluated once; otherwise M(q) at each configuration
  std::unique_ptr<Kinematics> kin_;             // workspace at the predicted configuration
  std::unique_ptr<KinematicDerivatives> deriv_;  // sensor Jacobians, G_i
  Eigen::PartialPivLU<Eigen::MatrixXd> reducedLu_, newtonLu_;
  std::vector<Eigen::MatrixXd> G_;  // f matrices n×n, ∂R(:,i)/∂q at the previous estimate
  Eigen::MatrixXd M_, Kf_, Cf_, Rdot_, A_, MR_, MRdot_, Wz_, Mbar_, rhs_ff_, sol_ff_, F_, Qc_,
      Pn_, Pdot_, FP_, hq_, hqp_, hqpp_, hz_, hzp_, hzpp_, Ha_, HaP_, Kt_, K_, KH_, J_;
  Eigen::VectorXd variance_, predicted_, fullInnovation_, nu_, X_, Xd_, Xn_, Xdn_, g_, dX_, w_2f_, qn_, qpn_,
      particular_n_, qppPrev_, zpp_, c_, Sc_, Q_, Qbar_, w_n_, u_n_, v_n_, w_f_;
  Eigen::VectorXi channels_;
  int available_ = 0;
  int lastIterations_ = 0;
};

}  // namespace mbobs::filters

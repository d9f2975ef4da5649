#pragma once
/// Derivatives of the matrix-R independent accelerations z̈ = M̄⁻¹ Q̄ (M̄ = RᵀMR,
/// Q̄ = Rᵀ(Q − M S c)) with respect to z and ż along the manifold (the toolbox's
/// eval_dzpp_dposvel), used by the errorEKF variants with a full transition Jacobian. With a
/// configuration-dependent mass matrix (a vehicle) M is evaluated at q and ∂z̈/∂z_i gains
/// −M̄⁻¹ Rᵀ (∂M/∂z_i) q̈ (the ∂M/∂q terms of Q̄ and M̄ together, q̈ = R z̈ + S c), ∂M/∂z_i the
/// derivative of M along R_i by central differences (2f evaluations of M; O(h²), h = 10⁻⁶);
/// with a constant one M is evaluated once and that term is zero.
#include <memory>

#include <Eigen/Core>

#include "mbobs/kinematics.hpp"
#include "mbobs/linear_solver.hpp"
#include "mbobs/model.hpp"

namespace mbobs {

class MBOBS_VISIBLE DynamicDerivatives {
public:
  explicit DynamicDerivatives(const Model& model);
  ~DynamicDerivatives();

  /// Evaluate at (q, q̇, t) with `extraForce` (n) added to Q (the force errorEKF_FE estimates).
  void compute(ConstVectorRef q, ConstVectorRef qp, double t, ConstVectorRef extraForce);

  const Eigen::VectorXd& accelerations() const { return zpp_; }          ///< z̈ (f)
  const Eigen::MatrixXd& byPosition() const { return dzppDz_; }          ///< ∂z̈/∂z (f×f)
  const Eigen::MatrixXd& byVelocity() const { return dzppDzp_; }         ///< ∂z̈/∂ż (f×f)
  const Eigen::MatrixXd& reducedMass() const { return reducedMass_; }    ///< M̄ = RᵀMR (f×f)

private:
  // The ∂M/∂q term of ∂z̈/∂z for a configuration-dependent M, added to dzppDz_.
  void addMassDerivativeTerm(ConstVectorRef q, const Eigen::MatrixXd& R);

  const Model& model_;
  bool constantMass_ = true;
  Eigen::MatrixXd Mshift_;
  Eigen::VectorXd qpp_, qShift_, dMqpp_;
  Kinematics kinematics_;
  std::unique_ptr<LinearSolver> reducedSolver_;
  Eigen::MatrixXd M_, K_, C_, phiqDot_, work_mn_, work_nn_, dScDq_, cq_, SPhiqDot_;
  Eigen::MatrixXd MR_, reducedMass_, dQbarDqp_, dQbarDq_, dQbarDz_, dzppDz_, dzppDzp_, Rz_,
      dMbar_, work_nf_, work_fn_, work_mf_;
  Eigen::VectorXd Q_, c_, Sc_, w_, u_, zpp_, reducedForce_, work_n_, work_f_, work_f2_;
};

}  // namespace mbobs

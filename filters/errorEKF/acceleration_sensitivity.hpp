#pragma once
/// errorEKF's "acceleration_jacobian": "dynamic" option. The error state holds δz and δż only,
/// so an acceleration reading's Jacobian normally sees the state error through kinematics alone
/// (gravity turned with the body, centripetal terms: ∂h/∂z at fixed z̈). On a vehicle that
/// attributes every force-model error to the body's attitude (1 m/s² looks like a 0.1 rad
/// tilt), and the corrected attitude then loads the tyres. With "dynamic" the reading also sees
/// how the error moves the accelerations through the forces, to first order:
///   δz̈ ≈ −M̄⁻¹ Rᵀ (K R δz + C R δż),  M̄ = RᵀMR,  K = −∂Q/∂q,  C = −∂Q/∂q̇,
/// leaving out ∂M/∂q, ∂R/∂q and the constraint-force terms (small beside the tyre and
/// suspension stiffness these are about). H then gains ∂h/∂z̈ · ∂z̈/∂(z, ż).
/// DOFs listed as kinematic-only ("acceleration_kinematic_dofs") get no ∂z̈/∂z column: a
/// vehicle's x and y reach the forces only through the terrain height under the tyres (slope ×
/// tyre stiffness, about 20 m/s² per metre on a 2 % grade), so with that column a force-model
/// error of 1 m/s² would pin the horizontal position to centimetres against the GPS.
/// Cost per step with acceleration readings, on a model with a sparse structure: M, K and C on
/// their patterns (no n×n matrix), one f-vector update per pattern entry for M R, K R and C R,
/// three f×n·n×f products and a Cholesky of M̄ (f×f); without one, M, K and C dense and three
/// n×n·n×f products. No allocation after construction.
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "mbobs/model.hpp"

namespace mbobs::filters {

class AccelerationSensitivity {
public:
  AccelerationSensitivity() = default;
  /// How M, K and C are evaluated: on the model's sparse patterns or dense; automatic = sparse
  /// when the model has a sparse structure (the two agree to round-off).
  enum class Path { automatic, sparse, dense };
  /// `kinematicOnly`: positions in independentIndices() of the DOFs without a ∂z̈/∂z column.
  AccelerationSensitivity(const Model& model, std::vector<int> kinematicOnly, Path path = Path::automatic);
  /// Evaluates ∂z̈/∂z and ∂z̈/∂ż at (q, q̇, t) with R (n×f) of the same q.
  void compute(const Eigen::VectorXd& q, const Eigen::VectorXd& qp, double t, const Eigen::MatrixXd& R);
  const Eigen::MatrixXd& byPosition() const { return dz_; }  ///< f×f
  const Eigen::MatrixXd& byVelocity() const { return dzp_; }  ///< f×f
  /// K̄ = RᵀKR (f×f, N/m in the DOFs' units), the reduced stiffness of the same evaluation,
  /// every column kept (acceleration_kinematic_dofs only clear byPosition()).
  const Eigen::MatrixXd& reducedStiffness() const { return reducedStiffness_; }

  bool sparse() const { return sparse_; }

private:
  void factorizeReducedMass();

  const Model* model_ = nullptr;
  std::vector<int> kinematicOnly_;
  bool sparse_ = false;
  // Sparse path: the patterns, their values, Rᵀ (f×n) and (M R)ᵀ, (K R)ᵀ, (C R)ᵀ (f×n each).
  SparsityPattern massPattern_, forcePattern_;
  Eigen::VectorXd massValues_, kValues_, cValues_;
  Eigen::MatrixXd Rt_, massWork_, kWork_, cWork_;
  // Dense path: M, K, C (n×n) and one n×f product at a time.
  Eigen::MatrixXd M_, K_, C_, work_;
  Eigen::MatrixXd reducedMass_, dz_, dzp_, reducedStiffness_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace mbobs::filters

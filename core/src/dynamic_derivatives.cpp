#include "mbobs/dynamic_derivatives.hpp"

namespace mbobs {

DynamicDerivatives::DynamicDerivatives(const Model& model)
    : model_(model), kinematics_(model), reducedSolver_(makeDenseLu(model.dofCount())) {
  const int n = model.coordinateCount();
  const int m = model.constraintCount();
  const int f = model.dofCount();
  M_.resize(n, n);
  model.massMatrix(Eigen::VectorXd::Zero(n), M_);
  constantMass_ = model.hasConstantMassMatrix();
  if (!constantMass_) {
    Mshift_.resize(n, n);
    qpp_.resize(n);
    qShift_.resize(n);
    dMqpp_.resize(n);
  }
  K_.resize(n, n);
  C_.resize(n, n);
  phiqDot_.resize(m, n);
  work_mn_.resize(m, n);
  work_nn_.resize(n, n);
  dScDq_.resize(n, n);
  cq_.resize(m, n);
  SPhiqDot_.resize(n, n);
  MR_.resize(n, f);
  reducedMass_.resize(f, f);
  dQbarDqp_.resize(f, n);
  dQbarDq_.resize(f, n);
  dQbarDz_.resize(f, f);
  dzppDz_.resize(f, f);
  dzppDzp_.resize(f, f);
  Rz_.resize(n, f);
  dMbar_.resize(f, f);
  work_nf_.resize(n, f);
  work_fn_.resize(f, n);
  work_mf_.resize(m, f);
  Q_.resize(n);
  c_.resize(m);
  Sc_.resize(n);
  w_.resize(n);
  u_.resize(m);
  zpp_.resize(f);
  reducedForce_.resize(f);
  work_n_.resize(n);
  work_f_.resize(f);
  work_f2_.resize(f);
}

DynamicDerivatives::~DynamicDerivatives() = default;

void DynamicDerivatives::compute(ConstVectorRef q, ConstVectorRef qp, double t,
                                 ConstVectorRef extraForce) {
  const int f = model_.dofCount();
  kinematics_.setTime(t);
  kinematics_.setConfiguration(q);
  const auto& R = kinematics_.R();
  if (!constantMass_) model_.massMatrix(q, M_);
  model_.forces(q, qp, t, Q_);
  Q_ += extraForce;
  model_.forceJacobians(q, qp, t, K_, C_);
  model_.constraintJacobianDot(q, qp, phiqDot_);
  model_.constraintJacobianDotTimesVelocity(q, qp, c_);
  c_ = kinematics_.drivingAcceleration() - c_;  // c = −Φ̇q q̇ + b̈
  kinematics_.applyS(c_, Sc_);

  // z̈ = M̄⁻¹ Rᵀ (Q − M S c)
  MR_.noalias() = M_ * R;
  reducedMass_.noalias() = R.transpose() * MR_;
  w_ = Q_;
  w_.noalias() -= M_ * Sc_;
  reducedForce_.noalias() = R.transpose() * w_;
  reducedSolver_->factorize(reducedMass_);
  reducedSolver_->solve(reducedForce_, zpp_);

  // ∂Q̄/∂q̇ = −Rᵀ (C + M S c_q̇), c_q̇ = −2 Φ̇q
  kinematics_.applySToColumns(phiqDot_, SPhiqDot_);
  work_nn_ = C_;
  work_nn_.noalias() -= 2.0 * (M_ * SPhiqDot_);
  dQbarDqp_.noalias() = R.transpose() * work_nn_;
  dQbarDqp_ = -dQbarDqp_;
  // ∂z̈/∂ż = M̄⁻¹ ∂Q̄/∂q̇ R
  work_fn_.leftCols(f).noalias() = dQbarDqp_ * R;
  for (int j = 0; j < f; ++j) {
    work_f_ = work_fn_.col(j);
    reducedSolver_->solve(work_f_, work_f2_);
    dzppDzp_.col(j) = work_f2_;
  }

  // ∂(Sc)/∂q = S (c_q − Φ̇q(q, Sc))
  model_.velocityTermJacobian(q, qp, cq_);
  cq_ = -cq_;
  model_.constraintJacobianDot(q, Sc_, work_mn_);
  work_mn_ = cq_ - work_mn_;
  kinematics_.applySToColumns(work_mn_, dScDq_);
  // ∂Q̄/∂q_k = (∂R/∂q_k)ᵀ w − Rᵀ (K(:,k) + M ∂(Sc)/∂q_k); (∂R/∂q_k)ᵀ w = −Rᵀ Φq,kᵀ Sᵀ w,
  // whose entry i is −(Φ̇q(q, R_i)ᵀ u)_k with u = Sᵀ w.
  work_nn_ = K_;
  work_nn_.noalias() += M_ * dScDq_;
  dQbarDq_.noalias() = R.transpose() * work_nn_;
  dQbarDq_ = -dQbarDq_;
  kinematics_.applySTranspose(w_, u_);
  for (int i = 0; i < f; ++i) {
    model_.constraintJacobianDot(q, R.col(i), work_mn_);
    dQbarDq_.row(i).noalias() -= u_.transpose() * work_mn_;
  }
  // dQ̄/dz = (∂Q̄/∂q − ∂Q̄/∂q̇ S Φ̇q) R
  work_fn_.noalias() = dQbarDq_;
  work_fn_.noalias() -= dQbarDqp_ * SPhiqDot_;
  dQbarDz_.noalias() = work_fn_ * R;

  // ∂z̈/∂z_i = M̄⁻¹ (dQ̄/dz_i − ∂M̄/∂z_i z̈), ∂M̄/∂z_i = R_{z,i}ᵀ M R + Rᵀ M R_{z,i},
  // R_{z,i} = −S Φ̇q(q, R_i) R.
  for (int i = 0; i < f; ++i) {
    model_.constraintJacobianDot(q, R.col(i), work_mn_);
    work_mf_.noalias() = work_mn_ * R;
    kinematics_.applySToColumns(work_mf_, Rz_);
    Rz_ = -Rz_;
    dMbar_.noalias() = Rz_.transpose() * MR_;
    work_nf_.noalias() = M_ * Rz_;
    dMbar_.noalias() += R.transpose() * work_nf_;
    work_f_ = dQbarDz_.col(i);
    work_f_.noalias() -= dMbar_ * zpp_;
    reducedSolver_->solve(work_f_, work_f2_);
    dzppDz_.col(i) = work_f2_;
  }
  if (!constantMass_) addMassDerivativeTerm(q, R);
}

void DynamicDerivatives::addMassDerivativeTerm(ConstVectorRef q, const Eigen::MatrixXd& R) {
  // ∂Q̄/∂q_k's −Rᵀ ∂M/∂q_k S c and ∂M̄/∂z_i's Rᵀ ∂M/∂z_i R z̈ together: −M̄⁻¹ Rᵀ (∂M/∂z_i) q̈.
  constexpr double h = 1e-6;
  qpp_ = Sc_;
  qpp_.noalias() += R * zpp_;
  for (Eigen::Index i = 0; i < R.cols(); ++i) {
    qShift_ = q + h * R.col(i);
    model_.massMatrix(qShift_, Mshift_);
    dMqpp_.noalias() = Mshift_ * qpp_;
    qShift_ = q - h * R.col(i);
    model_.massMatrix(qShift_, Mshift_);
    dMqpp_.noalias() -= Mshift_ * qpp_;
    dMqpp_ /= 2.0 * h;
    work_f_.noalias() = R.transpose() * dMqpp_;
    reducedSolver_->solve(work_f_, work_f2_);
    dzppDz_.col(i) -= work_f2_;
  }
}

}  // namespace mbobs

#include "mbobs/index_ops.hpp"
#include "mbobs/kinematics.hpp"

#include <cmath>

#include <Eigen/LU>

namespace mbobs {

struct Kinematics::Factorization {
  explicit Factorization(Eigen::Index m) : lu(m) {}
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
};

Kinematics::Kinematics(const Model& model, PositionSolverOptions options)
    : model_(model), options_(options) {
  const int n = model.coordinateCount();
  const int m = model.constraintCount();
  const int f = model.dofCount();
  if (m != n - f)
    throw InputError("model '" + model.name() + "': " + std::to_string(m) +
                     " constraints for " + std::to_string(n) + " coordinates and " +
                     std::to_string(f) + " DOFs; expected m = n − f");
  q_ = Eigen::VectorXd::Zero(n);
  phi_.resize(m);
  phiq_.resize(m, n);
  phiDependent_.resize(m, m);
  phiIndependent_.resize(m, f);
  R_ = Eigen::MatrixXd::Zero(n, f);
  rhs_.resize(m);
  delta_.resize(m);
  velocityTerm_.resize(m);
  b_ = Eigen::VectorXd::Zero(m);
  bDot_ = Eigen::VectorXd::Zero(m);
  bDdot_ = Eigen::VectorXd::Zero(m);
  lu_ = std::make_unique<Factorization>(m);
}

Kinematics::~Kinematics() = default;

void Kinematics::setTime(double t) {
  time_ = t;
  if (model_.hasDrivingConstraints()) model_.drivingTerms(t, b_, bDot_, bDdot_);
}

void Kinematics::factorize() {
  const auto& dep = model_.dependentIndices();
  const auto& ind = model_.independentIndices();
  gatherColumns(phiq_, dep, phiDependent_);
  gatherColumns(phiq_, ind, phiIndependent_);
  lu_->lu.compute(phiDependent_);
  const auto pivots = lu_->lu.matrixLU().diagonal().cwiseAbs();
  const double smallest = pivots.minCoeff();
  const double largest = pivots.maxCoeff();
  // NaN fails both comparisons, so a NaN configuration is reported here too.
  if (!(smallest > 1e-14 * largest) || !std::isfinite(largest))
    throw NumericalError("model '" + model_.name() +
                         "': the dependent block of the constraint Jacobian is singular "
                         "(a singular configuration or a NaN state)");
}

void Kinematics::setConfiguration(ConstVectorRef q) {
  q_ = q;
  model_.constraintJacobian(q_, phiq_);
  factorize();
  const auto& dep = model_.dependentIndices();
  const auto& ind = model_.independentIndices();
  for (int i = 0; i < model_.dofCount(); ++i) {
    rhs_ = -phiIndependent_.col(i);
    delta_.noalias() = lu_->lu.solve(rhs_);
    R_.col(i).setZero();
    scatter(delta_, dep, R_.col(i));
    R_(ind[static_cast<std::size_t>(i)], i) = 1.0;
  }
}

PositionSolveReport Kinematics::solvePosition(VectorRef q) {
  const auto& dep = model_.dependentIndices();
  PositionSolveReport report;
  model_.constraints(q, phi_);
  phi_ -= b_;
  report.residualNorm = phi_.norm();
  while (!(report.residualNorm <= options_.tolerance) && report.iterations < options_.maxIterations) {
    model_.constraintJacobian(q, phiq_);
    factorize();
    delta_.noalias() = lu_->lu.solve(-phi_);
    scatterAdd(delta_, dep, q);
    model_.constraints(q, phi_);
    phi_ -= b_;
    report.residualNorm = phi_.norm();
    ++report.iterations;
  }
  report.converged = report.residualNorm <= options_.tolerance;
  setConfiguration(q);
  return report;
}

void Kinematics::solveVelocity(ConstVectorRef zp, VectorRef qp) {
  rhs_.noalias() = -phiIndependent_ * zp;
  rhs_ += bDot_;
  delta_.noalias() = lu_->lu.solve(rhs_);
  scatter(delta_, model_.dependentIndices(), qp);
  scatter(zp, model_.independentIndices(), qp);
}

void Kinematics::solveAcceleration(ConstVectorRef qp, ConstVectorRef zpp, VectorRef qpp) {
  model_.constraintJacobianDotTimesVelocity(q_, qp, velocityTerm_);
  rhs_.noalias() = -phiIndependent_ * zpp;
  rhs_ -= velocityTerm_;
  rhs_ += bDdot_;
  delta_.noalias() = lu_->lu.solve(rhs_);
  scatter(delta_, model_.dependentIndices(), qpp);
  scatter(zpp, model_.independentIndices(), qpp);
}

void Kinematics::applyS(ConstVectorRef c, VectorRef out) {
  delta_.noalias() = lu_->lu.solve(c);
  scatter(delta_, model_.dependentIndices(), out);
  fill(model_.independentIndices(), 0.0, out);
}

void Kinematics::applySTranspose(ConstVectorRef w, VectorRef out) {
  gather(w, model_.dependentIndices(), rhs_);
  // P Φd = L U, so Φdᵀ x = w is Uᵀ Lᵀ (P x) = w: two triangular solves in place, then Pᵀ.
  // (Eigen's transpose().solve() allocates a temporary.)
  const auto& lu = lu_->lu.matrixLU();
  lu.triangularView<Eigen::Upper>().transpose().solveInPlace(rhs_);
  lu.triangularView<Eigen::UnitLower>().transpose().solveInPlace(rhs_);
  out.noalias() = lu_->lu.permutationP().transpose() * rhs_;
}

void Kinematics::applySToColumns(ConstMatrixRef c, MatrixRef out) {
  for (Eigen::Index j = 0; j < c.cols(); ++j) {
    rhs_ = c.col(j);
    delta_.noalias() = lu_->lu.solve(rhs_);
    auto column = out.col(j);
    scatter(delta_, model_.dependentIndices(), column);
    fill(model_.independentIndices(), 0.0, column);
  }
}

}  // namespace mbobs

#include "acceleration_sensitivity.hpp"

#include <utility>

#include "mbobs/error.hpp"

namespace mbobs::filters {

AccelerationSensitivity::AccelerationSensitivity(const Model& model, std::vector<int> kinematicOnly, Path path)
    : model_(&model), kinematicOnly_(std::move(kinematicOnly)) {
  const Eigen::Index n = model.coordinateCount(), f = model.dofCount();
  sparse_ = path == Path::sparse || (path == Path::automatic && model.hasSparseStructure());
  if (sparse_) {
    massPattern_ = model.massMatrixPattern();
    forcePattern_ = model.forceJacobianPattern();
    massValues_.resize(static_cast<Eigen::Index>(massPattern_.size()));
    kValues_.resize(static_cast<Eigen::Index>(forcePattern_.size()));
    cValues_.resize(kValues_.size());
    Rt_.resize(f, n);
    for (Eigen::MatrixXd* work : {&massWork_, &kWork_, &cWork_}) work->resize(f, n);
  } else {
    for (Eigen::MatrixXd* square : {&M_, &K_, &C_}) square->resize(n, n);
    work_.resize(n, f);
  }
  for (Eigen::MatrixXd* small : {&reducedMass_, &dz_, &dzp_, &reducedStiffness_}) small->resize(f, f);
  llt_ = Eigen::LLT<Eigen::MatrixXd>(f);
}

void AccelerationSensitivity::compute(const Eigen::VectorXd& q, const Eigen::VectorXd& qp, double t,
                                      const Eigen::MatrixXd& R) {
  if (sparse_) {
    // (A R)ᵀ column by column: column r gathers Σ_c A(r, c) Rᵀ(:, c) over the pattern entries,
    // contiguous f-vectors of Rᵀ; then RᵀAR = Rᵀ (A R).
    model_->massMatrixValues(q, massValues_);
    model_->forceJacobianValues(q, qp, t, kValues_, cValues_);
    Rt_ = R.transpose();
    massWork_.setZero();
    for (std::size_t e = 0; e < massPattern_.size(); ++e)
      massWork_.col(massPattern_.row[e]) += massValues_[static_cast<Eigen::Index>(e)] * Rt_.col(massPattern_.col[e]);
    kWork_.setZero();
    cWork_.setZero();
    for (std::size_t e = 0; e < forcePattern_.size(); ++e) {
      const auto column = Rt_.col(forcePattern_.col[e]);
      kWork_.col(forcePattern_.row[e]) += kValues_[static_cast<Eigen::Index>(e)] * column;
      cWork_.col(forcePattern_.row[e]) += cValues_[static_cast<Eigen::Index>(e)] * column;
    }
    reducedMass_.noalias() = Rt_ * massWork_.transpose();
    factorizeReducedMass();
    dz_.noalias() = -Rt_ * kWork_.transpose();
    dzp_.noalias() = -Rt_ * cWork_.transpose();
  } else {
    model_->massMatrix(q, M_);
    model_->forceJacobians(q, qp, t, K_, C_);
    work_.noalias() = M_ * R;
    reducedMass_.noalias() = R.transpose() * work_;
    factorizeReducedMass();
    work_.noalias() = K_ * R;
    dz_.noalias() = -R.transpose() * work_;
    work_.noalias() = C_ * R;
    dzp_.noalias() = -R.transpose() * work_;
  }
  reducedStiffness_ = -dz_;
  llt_.solveInPlace(dz_);
  for (const int j : kinematicOnly_) dz_.col(j).setZero();
  llt_.solveInPlace(dzp_);
}

void AccelerationSensitivity::factorizeReducedMass() {
  llt_.compute(reducedMass_);
  if (llt_.info() != Eigen::Success)
    throw NumericalError("errorEKF acceleration_jacobian \"dynamic\": the reduced mass matrix RᵀMR is not positive definite");
}

}  // namespace mbobs::filters

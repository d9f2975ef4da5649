#include "acceleration_sensitivity.hpp"

#include <utility>

#include "mbobs/error.hpp"

namespace mbobs::filters {

AccelerationSensitivity::AccelerationSensitivity(const Model& model, std::vector<int> kinematicOnly)
    : model_(&model), kinematicOnly_(std::move(kinematicOnly)) {
  const Eigen::Index n = model.coordinateCount(), f = model.dofCount();
  for (Eigen::MatrixXd* square : {&M_, &K_, &C_}) square->resize(n, n);
  for (Eigen::MatrixXd* small : {&reducedMass_, &dz_, &dzp_}) small->resize(f, f);
  work_.resize(n, f);
  llt_ = Eigen::LLT<Eigen::MatrixXd>(f);
}

void AccelerationSensitivity::compute(const Eigen::VectorXd& q, const Eigen::VectorXd& qp, double t,
                                      const Eigen::MatrixXd& R) {
  model_->massMatrix(q, M_);
  model_->forceJacobians(q, qp, t, K_, C_);
  work_.noalias() = M_ * R;
  reducedMass_.noalias() = R.transpose() * work_;
  llt_.compute(reducedMass_);
  if (llt_.info() != Eigen::Success)
    throw NumericalError("errorEKF acceleration_jacobian \"dynamic\": the reduced mass matrix RᵀMR is not positive definite");
  work_.noalias() = K_ * R;
  dz_.noalias() = -R.transpose() * work_;
  llt_.solveInPlace(dz_);
  for (const int j : kinematicOnly_) dz_.col(j).setZero();
  work_.noalias() = C_ * R;
  dzp_.noalias() = -R.transpose() * work_;
  llt_.solveInPlace(dzp_);
}

}  // namespace mbobs::filters

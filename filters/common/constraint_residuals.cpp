#include "constraint_residuals.hpp"

namespace mbobs::filters {

void ConstraintResiduals::initialize(const Model& model) {
  model_ = &model;
  driven_ = model.hasDrivingConstraints();
  const int m = model.constraintCount();
  b_ = Eigen::VectorXd::Zero(m);
  bDot_ = Eigen::VectorXd::Zero(m);
  bDdot_ = Eigen::VectorXd::Zero(m);
}

void ConstraintResiduals::setTime(double t) {
  if (driven_) model_->drivingTerms(t, b_, bDot_, bDdot_);
}

void ConstraintResiduals::position(ConstVectorRef q, VectorRef phi) const {
  model_->constraints(q, phi);
  if (driven_) phi -= b_;  // (skipped without inputs: Φ − 0 would turn a −0.0 into +0.0)
}

void ConstraintResiduals::offsetVelocity(VectorRef phiqTimesQp) const {
  if (driven_) phiqTimesQp -= bDot_;
}

}  // namespace mbobs::filters

#include <Eigen/LU>

#include "mbobs/dynamics.hpp"

namespace mbobs {
namespace {

class LagrangeBaumgarte final : public AccelerationSolver {
public:
  LagrangeBaumgarte(const Model& model, BaumgarteOptions options)
      : model_(model), options_(options) {
    const int n = model.coordinateCount();
    const int m = model.constraintCount();
    // Redundant rows make [M Φqᵀ; Φq 0] singular (the multipliers are not unique), and partial
    // pivoting would not notice: refused rather than solved into noise.
    if (m > n - model.dofCount())
      throw InputError("model '" + model.name() + "': " + std::to_string(m - (n - model.dofCount())) +
                       " redundant constraint(s) make the Lagrange multipliers' system singular; expected a "
                       "formulation that tolerates them: ali3p or matrixr");
    M_.resize(n, n);
    if (model.hasConstantMassMatrix()) model.massMatrix(Eigen::VectorXd::Zero(n), M_);
    phiq_.resize(m, n);
    phi_.resize(m);
    velocityTerm_.resize(m);
    constraintVelocity_.resize(m);
    b_ = Eigen::VectorXd::Zero(m);
    bDot_ = Eigen::VectorXd::Zero(m);
    bDdot_ = Eigen::VectorXd::Zero(m);
    Q_.resize(n);
    extra_ = Eigen::VectorXd::Zero(n);
    augmented_ = Eigen::MatrixXd::Zero(n + m, n + m);
    rhs_.resize(n + m);
    solution_.resize(n + m);
    lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(n + m);
  }
  std::string name() const override { return "lagrange-baumgarte"; }
  const Model& model() const override { return model_; }
  Eigen::VectorXd& extraForce() override { return extra_; }

  void accelerations(ConstVectorRef q, ConstVectorRef qp, double t, VectorRef qpp) override {
    const int n = model_.coordinateCount();
    const int m = model_.constraintCount();
    if (!model_.hasConstantMassMatrix()) model_.massMatrix(q, M_);
    model_.constraintJacobian(q, phiq_);
    model_.constraints(q, phi_);
    model_.constraintJacobianDotTimesVelocity(q, qp, velocityTerm_);
    model_.forces(q, qp, t, Q_);
    if (model_.hasDrivingConstraints()) {
      model_.drivingTerms(t, b_, bDot_, bDdot_);
      phi_ -= b_;
      velocityTerm_ -= bDdot_;
    }
    augmented_.topLeftCorner(n, n) = M_;
    augmented_.topRightCorner(n, m) = phiq_.transpose();
    augmented_.bottomLeftCorner(m, n) = phiq_;
    rhs_.head(n) = Q_ + extra_;
    const double e = options_.epsilon, w = options_.omega;
    constraintVelocity_.noalias() = phiq_ * qp;
    if (model_.hasDrivingConstraints()) constraintVelocity_ -= bDot_;
    rhs_.tail(m) = -velocityTerm_ - 2.0 * e * w * constraintVelocity_ - w * w * phi_;
    lu_.compute(augmented_);
    solution_.noalias() = lu_.solve(rhs_);
    qpp = solution_.head(n);
  }

private:
  const Model& model_;
  BaumgarteOptions options_;
  Eigen::MatrixXd M_, phiq_, augmented_;
  Eigen::VectorXd phi_, velocityTerm_, constraintVelocity_, b_, bDot_, bDdot_, Q_, extra_, rhs_, solution_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

}  // namespace

std::unique_ptr<AccelerationSolver> makeLagrangeBaumgarte(const Model& model,
                                                          BaumgarteOptions options) {
  return std::make_unique<LagrangeBaumgarte>(model, options);
}

}  // namespace mbobs

#include <Eigen/LU>

#include "mbobs/dynamics.hpp"
#include "mbobs/kinematics.hpp"

namespace mbobs {

AccelerationSolver::~AccelerationSolver() = default;

namespace {

class MatrixR final : public AccelerationSolver {
public:
  explicit MatrixR(const Model& model)
      : model_(model), kinematics_(model), reducedLu_(model.dofCount()) {
    const int n = model.coordinateCount();
    const int m = model.constraintCount();
    const int f = model.dofCount();
    M_.resize(n, n);
    if (model.hasConstantMassMatrix()) model.massMatrix(Eigen::VectorXd::Zero(n), M_);
    Q_.resize(n);
    extra_ = Eigen::VectorXd::Zero(n);
    c_.resize(m);
    Sc_.resize(n);
    MR_.resize(n, f);
    reducedMass_.resize(f, f);
    reducedForce_.resize(f);
    work_.resize(n);
    zpp_.resize(f);
  }
  std::string name() const override { return "matrixr"; }
  const Model& model() const override { return model_; }
  Eigen::VectorXd& extraForce() override { return extra_; }

  void accelerations(ConstVectorRef q, ConstVectorRef qp, double t, VectorRef qpp) override {
    kinematics_.setTime(t);
    kinematics_.setConfiguration(q);
    if (!model_.hasConstantMassMatrix()) model_.massMatrix(q, M_);
    const auto& R = kinematics_.R();
    model_.constraintJacobianDotTimesVelocity(q, qp, c_);
    c_ = kinematics_.drivingAcceleration() - c_;  // c = −Φ̇q q̇ + b̈
    kinematics_.applyS(c_, Sc_);
    model_.forces(q, qp, t, Q_);
    Q_ += extra_;
    MR_.noalias() = M_ * R;
    reducedMass_.noalias() = R.transpose() * MR_;
    work_ = Q_;
    work_.noalias() -= M_ * Sc_;
    reducedForce_.noalias() = R.transpose() * work_;
    reducedLu_.compute(reducedMass_);
    zpp_.noalias() = reducedLu_.solve(reducedForce_);
    kinematics_.solveAcceleration(qp, zpp_, qpp);
  }

private:
  const Model& model_;
  Kinematics kinematics_;
  Eigen::MatrixXd M_, MR_, reducedMass_;
  Eigen::VectorXd Q_, extra_, c_, Sc_, reducedForce_, work_, zpp_;
  Eigen::PartialPivLU<Eigen::MatrixXd> reducedLu_;
};

}  // namespace

std::unique_ptr<AccelerationSolver> makeMatrixR(const Model& model) {
  return std::make_unique<MatrixR>(model);
}

}  // namespace mbobs

#include "mbobs/index_ops.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/kinematics.hpp"

namespace mbobs {
namespace {

class ForwardEuler final : public TimeStepper {
public:
  explicit ForwardEuler(std::unique_ptr<AccelerationSolver> solver)
      : solver_(std::move(solver)), kinematics_(solver_->model()) {
    zpNew_.resize(solver_->model().dofCount());
  }
  std::string name() const override { return solver_->name() + "+euler"; }
  const Model& model() const override { return solver_->model(); }
  Eigen::VectorXd& extraForce() override { return solver_->extraForce(); }
  void reset() override {}
  void accelerations(ConstVectorRef q, ConstVectorRef qp, double t, VectorRef qpp) override {
    solver_->accelerations(q, qp, t, qpp);
  }
  StepReport step(State& s, double dt) override {
    const auto& ind = model().independentIndices();
    for (std::size_t i = 0; i < ind.size(); ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      zpNew_[k] = s.qp[ind[i]] + dt * s.qpp[ind[i]];
      s.q[ind[i]] += dt * s.qp[ind[i]];
    }
    kinematics_.setTime(s.t + dt);
    const auto position = kinematics_.solvePosition(s.q);
    kinematics_.solveVelocity(zpNew_, s.qp);
    s.t += dt;
    solver_->accelerations(s.q, s.qp, s.t, s.qpp);
    StepReport report;
    report.iterations = position.iterations;
    report.converged = position.converged;
    return report;
  }

private:
  std::unique_ptr<AccelerationSolver> solver_;
  Kinematics kinematics_;
  Eigen::VectorXd zpNew_;
};

}  // namespace

std::unique_ptr<TimeStepper> makeForwardEuler(std::unique_ptr<AccelerationSolver> solver) {
  return std::make_unique<ForwardEuler>(std::move(solver));
}

}  // namespace mbobs

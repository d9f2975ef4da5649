#include "mbobs/index_ops.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/kinematics.hpp"

namespace mbobs {

TimeStepper::~TimeStepper() = default;

namespace {

class Trapezoidal final : public TimeStepper {
public:
  Trapezoidal(std::unique_ptr<AccelerationSolver> solver, TrapezoidalOptions options)
      : solver_(std::move(solver)), options_(options), kinematics_(solver_->model()) {
    const int n = solver_->model().coordinateCount();
    const int f = solver_->model().dofCount();
    z_.resize(f);
    zp_.resize(f);
    zpp_.resize(f);
    zNew_.resize(f);
    zpNew_.resize(f);
    zppNew_.resize(f);
    qOld_.resize(n);
  }
  std::string name() const override { return solver_->name() + "+trapezoidal"; }
  const Model& model() const override { return solver_->model(); }
  Eigen::VectorXd& extraForce() override { return solver_->extraForce(); }
  void reset() override {}
  void accelerations(ConstVectorRef q, ConstVectorRef qp, double t, VectorRef qpp) override {
    solver_->accelerations(q, qp, t, qpp);
  }

  StepReport step(State& s, double dt) override {
    const auto& ind = model().independentIndices();
    gather(s.q, ind, z_);
    gather(s.qp, ind, zp_);
    gather(s.qpp, ind, zpp_);
    zppNew_ = zpp_;
    const double tNew = s.t + dt;
    kinematics_.setTime(tNew);
    StepReport report;
    report.converged = false;
    while (report.iterations < options_.maxIterations) {
      qOld_ = s.q;
      zNew_ = z_ + dt * zp_ + (0.25 * dt * dt) * (zpp_ + zppNew_);
      zpNew_ = zp_ + (0.5 * dt) * (zpp_ + zppNew_);
      scatter(zNew_, ind, s.q);
      kinematics_.solvePosition(s.q);
      kinematics_.solveVelocity(zpNew_, s.qp);
      solver_->accelerations(s.q, s.qp, tNew, s.qpp);
      gather(s.qpp, ind, zppNew_);
      ++report.iterations;
      report.correctionNorm = (qOld_ - s.q).norm();
      if (report.correctionNorm <= options_.tolerance) {
        report.converged = true;
        break;
      }
    }
    s.t = tNew;
    return report;
  }

private:
  std::unique_ptr<AccelerationSolver> solver_;
  TrapezoidalOptions options_;
  Kinematics kinematics_;
  Eigen::VectorXd z_, zp_, zpp_, zNew_, zpNew_, zppNew_, qOld_;
};

}  // namespace

std::unique_ptr<TimeStepper> makeTrapezoidal(std::unique_ptr<AccelerationSolver> solver,
                                             TrapezoidalOptions options) {
  return std::make_unique<Trapezoidal>(std::move(solver), options);
}

}  // namespace mbobs

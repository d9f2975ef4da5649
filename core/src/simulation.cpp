#include "mbobs/simulation.hpp"

#include <algorithm>
#include <cmath>

namespace mbobs {

State initialState(const Model& model, Kinematics& kinematics) {
  State s(model.coordinateCount());
  s.q = model.initialPositionGuess();
  kinematics.setTime(0.0);
  const auto report = kinematics.solvePosition(s.q);
  if (!report.converged && !(report.residualNorm < 1e-10))
    throw NumericalError("model '" + model.name() +
                         "': the initial position problem did not converge (‖Φ‖ = " +
                         std::to_string(report.residualNorm) + " after " +
                         std::to_string(report.iterations) + " iterations)");
  kinematics.solveVelocity(model.initialIndependentVelocity(), s.qp);
  auto matrixR = makeMatrixR(model);
  matrixR->accelerations(s.q, s.qp, 0.0, s.qpp);
  return s;
}

namespace {
double maxOf(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}
}  // namespace

double Trajectory::relativeEnergyDrift() const {
  if (t.empty()) return 0.0;
  double lo = totalEnergy(0), hi = lo;
  for (std::size_t i = 1; i < size(); ++i) {
    lo = std::min(lo, totalEnergy(i));
    hi = std::max(hi, totalEnergy(i));
  }
  return (hi - lo) / std::abs(totalEnergy(0));
}
double Trajectory::maxPositionResidual() const { return maxOf(positionResidual); }
double Trajectory::maxVelocityResidual() const { return maxOf(velocityResidual); }
double Trajectory::maxAccelerationResidual() const { return maxOf(accelerationResidual); }

Trajectory simulate(const Model& model, TimeStepper& stepper, const State& initial,
                    double duration, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw InputError("time step must be positive, got " + std::to_string(dt));
  if (!(duration >= 0.0) || !std::isfinite(duration))
    throw InputError("duration must be non-negative, got " + std::to_string(duration));
  const int n = model.coordinateCount();
  const int m = model.constraintCount();
  // ceil with a relative tolerance, so that 10/0.005 is 2000 steps and not 2001.
  const auto steps = static_cast<Eigen::Index>(std::ceil(duration / dt - 1e-9));
  Trajectory out;
  out.q.resize(steps + 1, n);
  out.qp.resize(steps + 1, n);
  out.qpp.resize(steps + 1, n);
  Eigen::VectorXd phi(m), velocityTerm(m), b(m), bDot(m), bDdot(m);
  b.setZero();
  bDot.setZero();
  bDdot.setZero();
  Eigen::MatrixXd phiq(m, n);
  auto record = [&](const State& s) {
    const auto row = static_cast<Eigen::Index>(out.t.size());
    out.t.push_back(s.t);
    out.q.row(row) = s.q.transpose();
    out.qp.row(row) = s.qp.transpose();
    out.qpp.row(row) = s.qpp.transpose();
    out.kineticEnergy.push_back(model.kineticEnergy(s.q, s.qp));
    out.potentialEnergy.push_back(model.potentialEnergy(s.q));
    if (model.hasDrivingConstraints()) model.drivingTerms(s.t, b, bDot, bDdot);
    model.constraints(s.q, phi);
    model.constraintJacobian(s.q, phiq);
    model.constraintJacobianDotTimesVelocity(s.q, s.qp, velocityTerm);
    out.positionResidual.push_back((phi - b).lpNorm<Eigen::Infinity>());
    out.velocityResidual.push_back((phiq * s.qp - bDot).lpNorm<Eigen::Infinity>());
    out.accelerationResidual.push_back(
        (phiq * s.qpp + velocityTerm - bDdot).lpNorm<Eigen::Infinity>());
  };
  stepper.reset();
  State s = initial;
  record(s);
  for (Eigen::Index i = 1; i <= steps; ++i) {
    s.t = initial.t + static_cast<double>(i - 1) * dt;  // no drift from repeated sums
    const auto report = stepper.step(s, dt);
    if (!report.converged) ++out.nonConvergedSteps;
    if (!s.q.allFinite() || !s.qp.allFinite() || !s.qpp.allFinite())
      throw NumericalError("simulation of '" + model.name() + "' with " + stepper.name() +
                           " produced a non-finite state at step " + std::to_string(i) +
                           " (t = " + std::to_string(s.t) + " s)");
    record(s);
  }
  return out;
}

}  // namespace mbobs

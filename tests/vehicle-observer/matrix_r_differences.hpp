#pragma once
// Central differences of the matrix-R accelerations of the DOFs on the vehicle, for the tests of
// the derivatives the observers use (errorEKF's acceleration sensitivity, errorEKF_FE's exact
// dynamic derivatives): z̈ at z0 + dz, ż0 + dż through the position and velocity problems.
#include <catch2/catch.hpp>

#include "mbobs/dynamics.hpp"
#include "mbobs/estimation.hpp"
#include "mbobs/index_ops.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/runner/experiment.hpp"

namespace mbobs_test {

/// A driving, loaded state of `model`: the last of `e`'s drive (its duration) on the model itself.
struct DrivingState {
  Eigen::VectorXd q, qp;
  double t = 0.0;
};
inline DrivingState drivingState(const mbobs::Model& model, const mbobs::runner::Experiment& e) {
  const auto g = mbobs::simulateGroundTruth(model, model, e.duration, e.dt, e.truthFormulation);
  const Eigen::Index last = static_cast<Eigen::Index>(g.truth.size()) - 1;
  return {g.truth.q.row(last).transpose(), g.truth.qp.row(last).transpose(), g.truth.t[static_cast<std::size_t>(last)]};
}

/// z̈ (f) at `s` and ∂z̈/∂z, ∂z̈/∂ż (f×f) by central differences of steps 10⁻⁶ and 10⁻⁴, with
/// `extraForce` (n) added to the model's forces.
struct MatrixRDifferences {
  Eigen::VectorXd zpp;
  Eigen::MatrixXd byPosition, byVelocity;
};
inline MatrixRDifferences matrixRDifferences(const mbobs::Model& model, const DrivingState& s,
                                             const Eigen::VectorXd& extraForce) {
  const auto& ind = model.independentIndices();
  const int f = model.dofCount(), n = model.coordinateCount();
  mbobs::Kinematics kinematics(model);
  kinematics.setTime(s.t);
  auto solver = mbobs::makeMatrixR(model);
  solver->extraForce() = extraForce;
  Eigen::VectorXd zp0(f), qpp(n);
  mbobs::gather(s.qp, ind, zp0);
  const auto zpp = [&](const Eigen::VectorXd& dz, const Eigen::VectorXd& dzp) {
    Eigen::VectorXd q = s.q, qp(n), out(f);
    mbobs::scatterAdd(dz, ind, q);
    REQUIRE(kinematics.solvePosition(q).converged);
    kinematics.setConfiguration(q);
    kinematics.solveVelocity(zp0 + dzp, qp);
    solver->accelerations(q, qp, s.t, qpp);
    mbobs::gather(qpp, ind, out);
    return out;
  };
  const double hz = 1e-6, hzp = 1e-4;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(f);
  MatrixRDifferences out{zpp(zero, zero), Eigen::MatrixXd(f, f), Eigen::MatrixXd(f, f)};
  for (int j = 0; j < f; ++j) {
    const Eigen::VectorXd e_j = Eigen::VectorXd::Unit(f, j);
    out.byPosition.col(j) = (zpp(hz * e_j, zero) - zpp(-hz * e_j, zero)) / (2 * hz);
    out.byVelocity.col(j) = (zpp(zero, hzp * e_j) - zpp(zero, -hzp * e_j)) / (2 * hzp);
  }
  return out;
}

}  // namespace mbobs_test

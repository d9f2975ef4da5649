// errorEKF_FE on the vehicle, whose mass matrix depends on the configuration: the exact dynamic
// derivatives its transition uses (DynamicDerivatives, with the ∂M/∂q term) against finite
// differences of the matrix-R accelerations, and the filter on the first seconds of the car-park
// drive (configs/vehicle-parking-lot.json).
#include <cmath>

#include <catch2/catch.hpp>

#include "car_park_scenario.hpp"
#include "mbobs/dynamic_derivatives.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/index_ops.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/registry.hpp"

namespace {
mbobs::runner::Experiment forceCarPark(double duration) {
  auto e = mbobs::runner::readExperimentFile(std::string(MBOBS_TEST_SOURCE_DIR) + "/configs/vehicle-parking-lot.json");
  e.duration = duration;
  return e;
}
}  // namespace

TEST_CASE("vehicle observer: the exact dynamic derivatives with a configuration-dependent mass matrix match "
          "finite differences of matrix R",
          "[vehicle][observer][errorEKF_FE]") {
  const auto e = forceCarPark(1.0);
  mbobs::runner::StudyFactory factory(e, false);
  const auto model = factory.filterModel(0);
  REQUIRE_FALSE(model->hasConstantMassMatrix());
  // A driving, loaded state 1 s into the drive, with a force at the DOFs as errorEKF_FE accumulates.
  const auto g = mbobs::simulateGroundTruth(*model, *model, e.duration, e.dt, e.truthFormulation);
  const Eigen::Index last = static_cast<Eigen::Index>(g.truth.size()) - 1;
  const Eigen::VectorXd q0 = g.truth.q.row(last).transpose(), qp0 = g.truth.qp.row(last).transpose();
  const double t = g.truth.t[static_cast<std::size_t>(last)];
  const auto& ind = model->independentIndices();
  const int f = model->dofCount(), n = model->coordinateCount();
  Eigen::VectorXd extra = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < f; ++k) extra[ind[static_cast<std::size_t>(k)]] = 50.0 * std::sin(1.0 + k);
  mbobs::DynamicDerivatives derivatives(*model);
  derivatives.compute(q0, qp0, t, extra);
  mbobs::Kinematics kinematics(*model);
  kinematics.setTime(t);
  auto solver = mbobs::makeMatrixR(*model);
  solver->extraForce() = extra;
  Eigen::VectorXd zp0(f), qpp(n);
  mbobs::gather(qp0, ind, zp0);
  const auto zpp = [&](const Eigen::VectorXd& dz, const Eigen::VectorXd& dzp) {
    Eigen::VectorXd q = q0, qp(n), out(f);
    mbobs::scatterAdd(dz, ind, q);
    REQUIRE(kinematics.solvePosition(q).converged);
    kinematics.setConfiguration(q);
    kinematics.solveVelocity(zp0 + dzp, qp);
    solver->accelerations(q, qp, t, qpp);
    mbobs::gather(qpp, ind, out);
    return out;
  };
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(f);
  CHECK((derivatives.accelerations() - zpp(zero, zero)).norm() < 1e-8 * (1.0 + zpp(zero, zero).norm()));
  const double hz = 1e-6, hzp = 1e-4;
  Eigen::MatrixXd byPosition(f, f), byVelocity(f, f);
  for (int j = 0; j < f; ++j) {
    const Eigen::VectorXd e_j = Eigen::VectorXd::Unit(f, j);
    byPosition.col(j) = (zpp(hz * e_j, zero) - zpp(-hz * e_j, zero)) / (2 * hz);
    byVelocity.col(j) = (zpp(zero, hzp * e_j) - zpp(zero, -hzp * e_j)) / (2 * hzp);
  }
  const double position = (derivatives.byPosition() - byPosition).norm() / byPosition.norm();
  const double velocity = (derivatives.byVelocity() - byVelocity).norm() / byVelocity.norm();
  WARN("exact dynamic derivatives on the vehicle against finite differences, relative (Frobenius): position "
       << position << ", velocity " << velocity);
  CHECK(position < 1e-5);
  CHECK(velocity < 1e-5);
}

TEST_CASE("vehicle observer: errorEKF_FE runs on the car and corrects it towards the truth",
          "[vehicle][observer][errorEKF_FE]") {
  const auto e = forceCarPark(4.0);
  const mbobs_test::CarParkScenario scenario(e, 0);
  auto filter = mbobs::PluginRegistry::instance().createFilter("errorEKF_FE");
  auto setup = scenario.factory->filterSetup(*scenario.model, scenario.sensors, 0, 0);
  setup.parameters = nlohmann::json::object();  // errorEKF_FE's defaults (errorEKF's vehicle keys are not its)
  filter->initialize(setup);
  const auto& g = scenario.g;
  double filterSquared = 0.0, uncorrectedSquared = 0.0;
  for (Eigen::Index i = 1; i <= g.steps(); ++i) {
    filter->step(scenario.readings[static_cast<std::size_t>(i - 1)]);
    const auto& s = filter->estimate();
    REQUIRE(s.q.allFinite());
    filterSquared += std::pow(s.q[0] - g.truth.q(i, 0), 2) + std::pow(s.q[1] - g.truth.q(i, 1), 2);
    uncorrectedSquared += std::pow(g.uncorrected.q(i, 0) - g.truth.q(i, 0), 2) +
                          std::pow(g.uncorrected.q(i, 1) - g.truth.q(i, 1), 2);
  }
  const double steps = static_cast<double>(g.steps());
  const double filterRmse = std::sqrt(filterSquared / steps), uncorrectedRmse = std::sqrt(uncorrectedSquared / steps);
  WARN("errorEKF_FE on the car park, Hall + GPS, 4 s: horizontal RMSE " << filterRmse << " m, uncorrected "
                                                                        << uncorrectedRmse << " m");
  CHECK(filterRmse < uncorrectedRmse);
}

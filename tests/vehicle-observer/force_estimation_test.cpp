// errorEKF_FE on the vehicle, whose mass matrix depends on the configuration: the exact dynamic
// derivatives its transition uses (DynamicDerivatives, with the ∂M/∂q term) against finite
// differences of the matrix-R accelerations, and the filter on the first seconds of the car-park
// drive (configs/vehicle-parking-lot.json).
#include <cmath>

#include <catch2/catch.hpp>

#include "car_park_scenario.hpp"
#include "mbobs/dynamic_derivatives.hpp"
#include "matrix_r_differences.hpp"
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
  const auto state = mbobs_test::drivingState(*model, e);
  const auto& ind = model->independentIndices();
  const int f = model->dofCount();
  Eigen::VectorXd extra = Eigen::VectorXd::Zero(model->coordinateCount());
  for (int k = 0; k < f; ++k) extra[ind[static_cast<std::size_t>(k)]] = 50.0 * std::sin(1.0 + k);
  mbobs::DynamicDerivatives derivatives(*model);
  derivatives.compute(state.q, state.qp, state.t, extra);
  const auto differences = mbobs_test::matrixRDifferences(*model, state, extra);
  const auto& byPosition = differences.byPosition;
  const auto& byVelocity = differences.byVelocity;
  CHECK((derivatives.accelerations() - differences.zpp).norm() < 1e-8 * (1.0 + differences.zpp.norm()));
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

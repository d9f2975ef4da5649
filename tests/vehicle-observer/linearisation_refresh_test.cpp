// errorEKF's "linearisation_refresh_steps": the rows of H of readings that need the
// linearisation (R, ∂q̇/∂z, ∂q̈/∂z and the dynamic sensitivity: the IMU's) are re-evaluated
// once they are n steps old. On the car park's IMU set the linearisations then drop from one a
// step to about one in n, and the estimate stays close to that of a linearisation at every step.
#include <cmath>
#include <memory>

#include <catch2/catch.hpp>

#include "car_park_scenario.hpp"
#include "dof_names.hpp"
#include "error_ekf.hpp"

TEST_CASE("vehicle observer: linearisation_refresh_steps keeps the IMU rows of H for n steps at little cost in "
          "accuracy",
          "[vehicle][observer][errorEKF]") {
  auto e = mbobs::runner::readExperimentFile(std::string(MBOBS_TEST_SOURCE_DIR) + "/configs/vehicle-parking-lot.json");
  e.duration = 2.0;
  const int set = 1;  // IMU + Hall + GPS: the IMU reads at every step
  REQUIRE(e.sensorSets[static_cast<std::size_t>(set)].name == "imu+hall+gps");
  const mbobs_test::CarParkScenario scenario(e, set);
  const auto& factory = *scenario.factory;
  const auto steps = static_cast<long>(scenario.readings.size());
  const auto& independent = scenario.model->independentIndices();
  const auto coordinateOf = [&](const char* dof) {
    return static_cast<Eigen::Index>(independent[static_cast<std::size_t>(mbobs::filters::dofPosition(*scenario.model, dof, "test"))]);
  };
  const Eigen::Index x = coordinateOf("x"), y = coordinateOf("y");

  const auto run = [&](int refresh, mbobs::filters::ErrorEkf& filter, std::vector<Eigen::Vector2d>& track) {
    auto setup = factory.filterSetup(*scenario.model, scenario.sensors, 0, set);
    setup.parameters["linearisation_refresh_steps"] = refresh;
    filter.initialize(setup);
    for (const auto& reading : scenario.readings) {
      filter.step(reading);
      track.emplace_back(filter.estimate().q[x], filter.estimate().q[y]);
    }
    REQUIRE(filter.health().nonConvergedIterations == 0);
  };
  mbobs::filters::ErrorEkf everyStep, everyTwentyFifth;
  std::vector<Eigen::Vector2d> fresh, kept;
  run(1, everyStep, fresh);
  run(25, everyTwentyFifth, kept);

  // One linearisation at every step with an IMU reading; with n = 25 one every 25 steps, and a
  // few more where a GPS reading's rows are older than that.
  CHECK(everyStep.phaseTimes().linearisations == steps);
  const long kept25 = everyTwentyFifth.phaseTimes().linearisations;
  CHECK(kept25 >= steps / 25);
  CHECK(kept25 <= 2 * (steps / 25 + 1));

  double largest = 0.0, truthError = 0.0;
  for (std::size_t i = 0; i < fresh.size(); ++i) {
    largest = std::max(largest, (fresh[i] - kept[i]).norm());
    const auto row = static_cast<Eigen::Index>(i + 1);  // after step i
    const Eigen::Vector2d truth(scenario.g.truth.q(row, x), scenario.g.truth.q(row, y));
    truthError = std::max(truthError, (fresh[i] - truth).norm());
  }
  WARN("over " << e.duration << " s: " << kept25 << " linearisations instead of " << steps
               << "; largest horizontal difference of the estimates " << largest << " m (largest error of the "
               << "estimate linearised at every step " << truthError << " m)");
  CHECK(largest > 0.0);      // the rows were kept
  CHECK(largest < 0.02);     // 2 cm, a twenty-fifth of the GPS σ
}

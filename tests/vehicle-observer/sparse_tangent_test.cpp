// errorEKF's "sparse_tangent" reaches ALI3-P's tangent on the vehicle's sparse path: the
// Cholesky of the symmetric parts of the tyres' K and C is a quasi-Newton iteration (more Newton
// iterations a step than the LU of the full tangent), converging to the same step equations.
#include <memory>

#include <catch2/catch.hpp>

#include "car_park_scenario.hpp"
#include "error_ekf.hpp"

TEST_CASE("vehicle observer: sparse_tangent chooses the factorization of ALI3-P's tangent", "[vehicle][observer][errorEKF]") {
  auto e = mbobs::runner::readExperimentFile(std::string(MBOBS_TEST_SOURCE_DIR) + "/configs/vehicle-parking-lot.json");
  e.duration = 0.4;
  const int set = 0;  // Hall + GPS
  const mbobs_test::CarParkScenario scenario(e, set);
  const auto run = [&](const char* tangent, mbobs::filters::ErrorEkf& filter) {
    auto setup = scenario.factory->filterSetup(*scenario.model, scenario.sensors, 0, set);
    setup.parameters["sparse_tangent"] = tangent;
    filter.initialize(setup);
    for (const auto& reading : scenario.readings) filter.step(reading);
    CHECK(filter.resolvedParameters().at("sparse_tangent") == tangent);
    CHECK(filter.health().nonConvergedIterations == 0);
  };
  mbobs::filters::ErrorEkf lu, cholesky;
  run("lu", lu);
  run("cholesky", cholesky);
  const auto steps = static_cast<double>(scenario.readings.size());
  const double luIterations = static_cast<double>(lu.phaseTimes().dynamicsIterations) / steps;
  const double choleskyIterations = static_cast<double>(cholesky.phaseTimes().dynamicsIterations) / steps;
  const double difference = (lu.estimate().q - cholesky.estimate().q).cwiseAbs().maxCoeff();
  WARN("Newton iterations a step: LU " << luIterations << ", Cholesky " << choleskyIterations
                                       << "; largest coordinate difference after " << e.duration << " s: " << difference);
  CHECK(choleskyIterations > luIterations + 0.2);
  CHECK(difference < 1e-3);  // the same filter, up to the projections' metric and the Newton tolerance
}

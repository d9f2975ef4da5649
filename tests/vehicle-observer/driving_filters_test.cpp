// The filters that take the car's steering, a driving constraint Φ(q) = b(t), in their own
// constraint problems (CEKF, SCKF, DIEKFpm, DEKFprojections) on the first seconds of the car-park
// drive, with the parameters of configs/comparison-vehicle.json: each is accepted, keeps a finite
// estimate on the constraints with the steering's b(t), and does not diverge (its horizontal error
// stays below the uncorrected model's).
#include <cmath>
#include <set>
#include <string>

#include <catch2/catch.hpp>

#include "car_park_scenario.hpp"

namespace {
const std::set<std::string> kDrivenFilters{"CEKF", "SCKF", "DIEKFpm", "DEKFprojections"};
}  // namespace

TEST_CASE("vehicle observer: the filters with their own constraint problems run on the steered car",
          "[vehicle][observer][driving]") {
  auto e = mbobs::runner::readExperimentFile(std::string(MBOBS_TEST_SOURCE_DIR) + "/configs/comparison-vehicle.json");
  e.duration = 3.0;
  const mbobs_test::CarParkScenario scenario(e, 0);  // Hall + GPS
  const auto& g = scenario.g;
  const auto& model = *scenario.model;
  const int m = model.constraintCount();
  Eigen::VectorXd phi(m), b(m), bDot(m), bDdot(m);
  int ran = 0;
  for (std::size_t f = 0; f < e.filters.size(); ++f) {
    if (!kDrivenFilters.contains(e.filters[f].plugin)) continue;
    INFO(e.filters[f].name);
    auto filter = scenario.factory->filter(static_cast<int>(f));
    REQUIRE_NOTHROW(filter->initialize(scenario.factory->filterSetup(model, scenario.sensors, static_cast<int>(f), 0)));
    double filterSquared = 0.0, uncorrectedSquared = 0.0, maxResidual = 0.0, maxSteering = 0.0;
    for (Eigen::Index i = 1; i <= g.steps(); ++i) {
      filter->step(scenario.readings[static_cast<std::size_t>(i - 1)]);
      const auto& s = filter->estimate();
      REQUIRE(s.q.allFinite());
      REQUIRE(s.qp.allFinite());
      model.constraints(s.q, phi);
      model.drivingTerms(s.t, b, bDot, bDdot);
      maxResidual = std::max(maxResidual, (phi - b).lpNorm<Eigen::Infinity>());
      maxSteering = std::max(maxSteering, b.lpNorm<Eigen::Infinity>());
      filterSquared += std::pow(s.q[0] - g.truth.q(i, 0), 2) + std::pow(s.q[1] - g.truth.q(i, 1), 2);
      uncorrectedSquared += std::pow(g.uncorrected.q(i, 0) - g.truth.q(i, 0), 2) +
                            std::pow(g.uncorrected.q(i, 1) - g.truth.q(i, 1), 2);
    }
    const double steps = static_cast<double>(g.steps());
    const double rmse = std::sqrt(filterSquared / steps), uncorrected = std::sqrt(uncorrectedSquared / steps);
    WARN(e.filters[f].name << " on the car park, Hall + GPS, " << e.duration << " s: horizontal RMSE " << rmse
                           << " m (uncorrected " << uncorrected << " m), max |Φ − b| " << maxResidual
                           << " (max |b| " << maxSteering << ")");
    CHECK(rmse < uncorrected);
    CHECK(maxResidual < 1e-2 * maxSteering);  // the steering rows hold b(t), not 0
    ++ran;
  }
  CHECK(ran == static_cast<int>(kDrivenFilters.size()));
}

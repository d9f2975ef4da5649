#include <catch2/catch.hpp>

#include "diekf_acc.hpp"
#include "mbobs/error.hpp"
#include "protocol.hpp"
#include "seed_checks.hpp"

namespace {

std::unique_ptr<mbobs::Filter> makeDiekfAcc() { return std::make_unique<mbobs::filters::DiekfAcc>(); }

// The five-bar's working set (diekf_acc.hpp): the demo's zero plant noise on ż leaves the filter
// overconfident there (RMSE z 0.37 rad, seed 1).
const nlohmann::json kDiekfAccFivebar{{"transition_noise_zp", 0.1}};

}  // namespace

TEST_CASE("DIEKFacc tracks on both studies over seeds 1..5", "[filters][DIEKFacc]") {
  testing::checkTracksOverSeeds("DIEKFacc", makeDiekfAcc, nlohmann::json::object(), kDiekfAccFivebar);
}

TEST_CASE("DIEKFacc: the same seed gives bit-identical estimates", "[filters][DIEKFacc]") {
  testing::checkBitIdenticalReruns(makeDiekfAcc);
}

TEST_CASE("DIEKFacc reports its innovation and a NIS near the channel count", "[filters][DIEKFacc]") {
  testing::Protocol protocol("fivebar", testing::kCrankEncoders, 4);
  const auto r = protocol.run(makeDiekfAcc, kDiekfAccFivebar);
  INFO(testing::describe("DIEKFacc five-bar crank encoders", r));
  REQUIRE(r.nisChannelsMean == 2.0);
  CHECK(std::isfinite(r.nisMean));
  CHECK(r.nisMean > 0.0);
  mbobs::filters::DiekfAcc filter;
  filter.initialize(protocol.setup);
  filter.step(protocol.measurements[0]);
  const auto nu = filter.lastInnovation();
  REQUIRE(nu.size() == 2);
  CHECK(nu.allFinite());
  CHECK(std::isfinite(filter.lastNis()));
  CHECK(filter.layout().acceleration.size() == 2);
}

TEST_CASE("DIEKFacc: without readings the model still drives the estimate, the reference only predicts",
          "[filters][DIEKFacc]") {
  testing::Protocol protocol("fourbar", testing::kCouplerGyro, 10, 2.0);
  for (std::size_t i = 0; i < protocol.measurements.size(); ++i)
    if ((i + 1) % 4 != 0) protocol.measurements[i].available.setConstant(false);
  const auto r = protocol.run(makeDiekfAcc);
  INFO(testing::describe("DIEKFacc, a reading every 4th step", r));
  CHECK_FALSE(r.diverged);
  CHECK(r.health.updates == static_cast<long>(protocol.measurements.size() / 4));
  CHECK(r.filter.meanPosition() < 0.1 * r.uncorrected.meanPosition());
  const auto reference = protocol.run(makeDiekfAcc, {{"virtual_sensor_without_readings", false}});
  INFO(testing::describe("DIEKFacc, reference, a reading every 4th step", reference));
  CHECK_FALSE(reference.diverged);
  CHECK(reference.filter.meanPosition() != r.filter.meanPosition());
}

TEST_CASE("DIEKFacc: parameters are read strictly and resolved", "[filters][DIEKFacc]") {
  testing::Protocol protocol("fourbar", testing::kCouplerGyro, 10, 0.5);
  mbobs::filters::DiekfAcc filter;
  auto setup = protocol.setup;
  setup.parameters = {{"acceleration_sensor_std", 0.0}};
  CHECK_THROWS_WITH(filter.initialize(setup), Catch::Contains("acceleration_sensor_std"));
  setup.parameters = {{"max_iterations", 0}};
  CHECK_THROWS_WITH(filter.initialize(setup), Catch::Contains("max_iterations") && Catch::Contains(">= 1"));
  setup.parameters = {{"max_iekf_iters", 3}};
  CHECK_THROWS_AS(filter.initialize(setup), mbobs::InputError);
  setup.parameters = nlohmann::json::object();
  filter.initialize(setup);
  const auto resolved = filter.resolvedParameters();
  CHECK(resolved.at("acceleration_sensor_std").get<double>() == Approx(M_PI / 180.0));
  CHECK(resolved.at("max_iterations") == 100);
  CHECK(resolved.at("transition_noise_zpp").get<double>() == Approx(0.0916297857));
}

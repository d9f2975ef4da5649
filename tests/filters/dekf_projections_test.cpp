#include <catch2/catch.hpp>

#include "dekf_projections.hpp"
#include "mbobs/error.hpp"
#include "protocol.hpp"
#include "seed_checks.hpp"

namespace {

std::unique_ptr<mbobs::Filter> makeDekfProjections() {
  return std::make_unique<mbobs::filters::DekfProjections>();
}

// The class defaults of the noise the filter uses (deg(1)², deg(50)²): the demo's zeros make Q = 0
// (see the last test case).
const nlohmann::json kClassNoise{{"transition_noise_z", 3.0461741978670857e-4},
                                 {"transition_noise_zp", 0.76154354946677142}};

nlohmann::json withClassNoise(nlohmann::json parameters) {
  parameters.update(kClassNoise);
  return parameters;
}

}  // namespace

TEST_CASE("DEKFprojections tracks on both studies over seeds 1..5", "[filters][DEKFprojections]") {
  testing::checkTracksOverSeeds("DEKFprojections", makeDekfProjections, kClassNoise, kClassNoise);
}

TEST_CASE("DEKFprojections: the same seed gives bit-identical estimates", "[filters][DEKFprojections]") {
  testing::checkBitIdenticalReruns(makeDekfProjections, kClassNoise);
}

TEST_CASE("DEKFprojections: estimates stay on the constraints", "[filters][DEKFprojections]") {
  testing::Protocol protocol("fivebar", testing::kCrankEncoders, 10, 1.0);
  mbobs::filters::DekfProjections filter;
  auto setup = protocol.setup;
  setup.parameters = kClassNoise;
  filter.initialize(setup);
  const auto& model = *protocol.filterModel;
  Eigen::VectorXd phi(model.constraintCount()), velocity(model.constraintCount());
  Eigen::MatrixXd phiq(model.constraintCount(), model.coordinateCount());
  for (const auto& m : protocol.measurements) {
    filter.step(m);
    const auto& x = filter.estimate();
    model.constraints(x.q, phi);
    model.constraintJacobian(x.q, phiq);
    velocity.noalias() = phiq * x.qp;
    REQUIRE(phi.norm() <= 1e-5);
    // q̇ is projected with the Φq of the last pass, one position correction before the final q.
    REQUIRE(velocity.norm() <= 1e-4 * (1.0 + x.qp.norm()));
  }
  CHECK(filter.health().nonConvergedIterations == 0);
}

TEST_CASE("DEKFprojections: steps without readings predict and project, the reference's failure on request",
          "[filters][DEKFprojections]") {
  testing::Protocol protocol("fourbar", testing::kCouplerGyro, 10, 2.0);
  for (std::size_t i = 0; i < protocol.measurements.size(); ++i)
    if ((i + 1) % 4 != 0) protocol.measurements[i].available.setConstant(false);
  const auto r = protocol.run(makeDekfProjections, kClassNoise);
  INFO(testing::describe("DEKFprojections, a reading every 4th step", r));
  CHECK_FALSE(r.diverged);
  CHECK(r.health.updates == static_cast<long>(protocol.measurements.size() / 4));
  CHECK(r.filter.meanPosition() < 0.1 * r.uncorrected.meanPosition());
  const auto failing = protocol.run(makeDekfProjections, withClassNoise({{"reference_fail_without_readings", true}}));
  CHECK(failing.diverged);
  CHECK(failing.divergedAtStep == 1);
  CHECK_THAT(failing.message, Catch::Contains("no reading") && Catch::Contains("reference_fail_without_readings"));
}

TEST_CASE("DEKFprojections: the projection's iteration limit is reported as health", "[filters][DEKFprojections]") {
  testing::Protocol protocol("fourbar", testing::kCouplerGyro, 10, 0.5);
  // One pass cannot reach 1e-15 on a curved constraint: every step hits the limit.
  const auto r = protocol.run(makeDekfProjections,
                              withClassNoise({{"max_projection_iterations", 1}, {"projection_tolerance", 1e-15}}));
  CHECK(r.health.nonConvergedIterations == protocol.groundTruth.steps());
  const auto fine = protocol.run(makeDekfProjections, kClassNoise);
  CHECK(fine.health.nonConvergedIterations == 0);
}

TEST_CASE("DEKFprojections: parameters are read strictly, resolved and take effect", "[filters][DEKFprojections]") {
  testing::Protocol protocol("fourbar", testing::kCouplerGyro, 10, 1.0);
  mbobs::filters::DekfProjections filter;
  auto setup = protocol.setup;
  setup.parameters = {{"max_projection_iterations", 0}};
  CHECK_THROWS_WITH(filter.initialize(setup), Catch::Contains("max_projection_iterations") && Catch::Contains(">= 1"));
  setup.parameters = {{"projection_weight", 1.0}};
  CHECK_THROWS_WITH(filter.initialize(setup), Catch::Contains("projection_weight"));
  setup.parameters = {{"projection_sensor_weight", -1.0}};
  CHECK_THROWS_AS(filter.initialize(setup), mbobs::InputError);
  setup.parameters = nlohmann::json::object();
  filter.initialize(setup);
  const auto resolved = filter.resolvedParameters();
  CHECK(resolved.at("max_projection_iterations") == 100);
  CHECK(resolved.at("reference_jacobian_offset") == false);
  CHECK(resolved.at("projection_sensor_weight").get<double>() == 1e3);
  CHECK(resolved.at("projection") == "joint");
  CHECK(resolved.at("transition_noise_z").get<double>() == 0.0);  // the demo's value
  CHECK(filter.layout().position == std::vector<int>{4});
  testing::Protocol encoders("fivebar", testing::kCrankEncoders, 10, 1.0);
  const auto base = encoders.run(makeDekfProjections, withClassNoise({{"projection", "reference"}}), true);
  const auto offset = encoders.run(makeDekfProjections,
                                   withClassNoise({{"projection", "reference"}, {"reference_jacobian_offset", true}}), true);
  CHECK_FALSE(testing::sameHistory(base, offset));
  CHECK(testing::tracks(base));
  CHECK(testing::tracks(offset));
}

TEST_CASE("DEKFprojections: with the demo tuning its plant noise is zero and the filter does not track",
          "[filters][DEKFprojections]") {
  // docs/filters.md: Q = diag(transition_noise_z·Δt, transition_noise_zp·Δt) with the demo's zeros.
  // (Five seconds: long enough for the lost track to show in the RMSE.)
  testing::Protocol protocol("fourbar", testing::kCouplerGyro, 10, 5.0);
  const auto r = protocol.run(makeDekfProjections);
  INFO(testing::describe("DEKFprojections, the demo's noise", r));
  CHECK_FALSE(testing::tracks(r));
}

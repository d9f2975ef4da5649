#include <catch2/catch.hpp>

#include "mbobs/error.hpp"
#include "protocol.hpp"
#include "ukf.hpp"

namespace {

std::unique_ptr<mbobs::Filter> makeUkf() { return std::make_unique<mbobs::filters::Ukf>(); }

void reportUkf(const std::string& label, const mbobs::EstimationResult& r) {
  WARN("UKF " << label << ": RMSE z " << r.filter.meanPosition() << " zp " << r.filter.meanVelocity()
              << " zpp " << r.filter.meanAcceleration() << " | uncorrected z "
              << r.uncorrected.meanPosition() << " | " << r.microsecondsPerStep << " us/step"
              << (r.diverged ? " DIVERGED at step " + std::to_string(r.divergedAtStep) + ": " + r.message
                             : std::string())
              << " | npd " << r.health.notPositiveDefinite << " nonconverged "
              << r.health.nonConvergedIterations << " updates " << r.health.updates << " nees "
              << r.neesMean);
}

/// The protocol's run with the median time of `repetitions` runs (accuracy from the first).
mbobs::EstimationResult runUkfTimed(const testing::Protocol& protocol, int repetitions = 3) {
  mbobs::EstimationOptions options;
  options.timingRepetitions = repetitions;
  return mbobs::runEstimation(makeUkf, protocol.setup, protocol.groundTruth, protocol.measurements, options);
}

}  // namespace

TEST_CASE("UKF weights match the toolbox's mbeEstimatorUKF", "[filters][UKF]") {
  const auto w2 = mbobs::filters::unscentedWeights(2, 1e-3, 2.0, 0.0);
  CHECK(w2.gamma == Approx(1.41421356e-3).epsilon(1e-8));
  CHECK(w2.mean0 == Approx(-999999.0).epsilon(1e-12));
  CHECK(w2.covariance0 == Approx(-999996.0).epsilon(1e-11));
  CHECK(w2.others == Approx(250000.0).epsilon(1e-12));
  const auto w4 = mbobs::filters::unscentedWeights(4, 1e-3, 2.0, 0.0);
  CHECK(w4.gamma == Approx(2.0e-3).epsilon(1e-12));
  CHECK(w4.mean0 == Approx(-999999.0).epsilon(1e-12));
  CHECK(w4.covariance0 == Approx(-999996.0).epsilon(1e-11));
  CHECK(w4.others == Approx(125000.0).epsilon(1e-12));
  // The mean weights sum to one for any scaling.
  for (const auto& w : {w2, mbobs::filters::unscentedWeights(4, 0.5, 0.0, 1.0)}) {
    const int L = w.others == 250000.0 ? 2 : 4;
    CHECK(w.mean0 + 2 * L * w.others == Approx(1.0).epsilon(1e-9));
  }
}

TEST_CASE("UKF on the four-bar with a coupler gyroscope", "[filters][UKF]") {
  testing::Protocol protocol("fourbar", testing::kCouplerGyro);
  const auto r = runUkfTimed(protocol);
  reportUkf("four-bar coupler gyro, seed 10", r);
  CHECK_FALSE(r.diverged);
  CHECK(r.filter.meanPosition() < 0.1 * r.uncorrected.meanPosition());
  CHECK(r.health.updates == protocol.groundTruth.steps());
  CHECK(r.health.notPositiveDefinite == 0);
}

TEST_CASE("UKF on the five-bar with encoders on both cranks", "[filters][UKF]") {
  testing::Protocol protocol("fivebar", testing::kCrankEncoders);
  const auto r = runUkfTimed(protocol);
  reportUkf("five-bar crank encoders, seed 10", r);
  CHECK_FALSE(r.diverged);
  CHECK(r.filter.meanPosition() < 0.1 * r.uncorrected.meanPosition());
  CHECK(r.health.notPositiveDefinite == 0);
}

TEST_CASE("UKF four-bar coupler gyro: mean over seeds 1..5 matches the toolbox (Octave) in magnitude",
          "[filters][UKF]") {
  // The toolbox under GNU Octave (one realisation, LB + trapezoidal): RMSE z 0.0279149, zp
  // 0.0218243, zpp 0.393150.
  const double reference[3] = {0.0279149, 0.0218243, 0.393150};
  double mean[3] = {0.0, 0.0, 0.0};
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    testing::Protocol protocol("fourbar", testing::kCouplerGyro, seed);
    const auto r = protocol.run(makeUkf);
    REQUIRE_FALSE(r.diverged);
    mean[0] += r.filter.meanPosition() / 5.0;
    mean[1] += r.filter.meanVelocity() / 5.0;
    mean[2] += r.filter.meanAcceleration() / 5.0;
  }
  WARN("UKF four-bar coupler gyro, seeds 1..5: mean RMSE z " << mean[0] << " zp " << mean[1]
                                                           << " zpp " << mean[2]);
  for (int k = 0; k < 3; ++k) {
    INFO("quantity " << k << ": " << mean[k] << " vs reference " << reference[k]);
    CHECK(mean[k] > 0.5 * reference[k]);
    CHECK(mean[k] < 2.0 * reference[k]);
  }
}

TEST_CASE("UKF: the same seed gives bit-identical estimates", "[filters][UKF]") {
  for (const auto& [model, sensors] :
       {std::pair{std::string("fourbar"), testing::kCouplerGyro}, std::pair{std::string("fivebar"), testing::kCrankEncoders}}) {
    testing::Protocol first(model, sensors, 3, 2.0);
    testing::Protocol second(model, sensors, 3, 2.0);
    const auto a = first.run(makeUkf, nlohmann::json::object(), true);
    const auto b = second.run(makeUkf, nlohmann::json::object(), true);
    REQUIRE(a.q.rows() == b.q.rows());
    CHECK((a.q.array() == b.q.array()).all());
    CHECK((a.qp.array() == b.qp.array()).all());
    CHECK((a.qpp.array() == b.qpp.array()).all());
    // Row 0 (the initial estimate) has no covariance entry: NaN in both.
    const auto rows = a.positionStd.rows() - 1;
    CHECK((a.positionStd.bottomRows(rows).array() == b.positionStd.bottomRows(rows).array()).all());
    CHECK((a.velocityStd.bottomRows(rows).array() == b.velocityStd.bottomRows(rows).array()).all());
  }
}

TEST_CASE("UKF: the Euler variant of the demo runs and differs from trapezoidal", "[filters][UKF]") {
  testing::Protocol protocol("fourbar", testing::kCouplerGyro);
  const auto trapezoidal = protocol.run(makeUkf, nlohmann::json::object(), true);
  const auto euler = protocol.run(makeUkf, {{"integrator", "euler"}}, true);
  reportUkf("four-bar coupler gyro, Euler per sigma point", euler);
  CHECK_FALSE(euler.diverged);
  CHECK(euler.filter.meanPosition() < 0.1 * euler.uncorrected.meanPosition());
  CHECK_FALSE((trapezoidal.q.array() == euler.q.array()).all());
}

TEST_CASE("UKF: the ALI3-P integrator per sigma point tracks as the trapezoidal one on the four-bar",
          "[filters][UKF]") {
  // The two integrate the same model with the same accuracy order: their estimates must agree
  // far better than either agrees with the truth.
  testing::Protocol protocol("fourbar", testing::kCouplerGyro, 10, 2.0);
  const auto trapezoidal = protocol.run(makeUkf, nlohmann::json::object(), true);
  const auto ali3p = protocol.run(makeUkf, {{"integrator", "ali3p"}, {"penalty", 1e9}}, true);
  reportUkf("four-bar coupler gyro, ALI3-P per sigma point", ali3p);
  REQUIRE_FALSE(ali3p.diverged);
  const double gap = (ali3p.q - trapezoidal.q).cwiseAbs().maxCoeff();
  INFO("largest difference of q between the integrators: " << gap << "; position RMSE "
                                                           << ali3p.filter.meanPosition());
  CHECK(ali3p.filter.meanPosition() < 1.1 * trapezoidal.filter.meanPosition());
  CHECK(gap < 0.1 * ali3p.filter.meanPosition());
  // The penalty is ALI3-P's only.
  CHECK_THROWS_WITH(protocol.run(makeUkf, {{"penalty", 1e9}}),
                    Catch::Contains("penalty") && Catch::Contains("\"trapezoidal\""));
  CHECK_THROWS_WITH(protocol.run(makeUkf, {{"integrator", "ali3p"}, {"penalty", 0.0}}),
                    Catch::Contains("penalty"));
}

TEST_CASE("UKF: a covariance with an eigenvalue <= min_eigenvalue stops the run (toolbox #30)",
          "[filters][UKF]") {
  testing::Protocol protocol("fourbar", testing::kCouplerGyro, 10, 1.0);
  // P0 with a zero variance of z: the first step cannot draw its sigma points.
  const auto r = protocol.run(makeUkf, {{"init_var_z", 0.0}});
  CHECK(r.diverged);
  CHECK(r.divergedAtStep == 1);
  CHECK(r.health.notPositiveDefinite == 1);
  CHECK_THAT(r.message, Catch::Contains("not positive definite"));
  // A threshold above the smallest initial eigenvalue (deg(5)² = 7.6e-3) also stops it ...
  const auto strict = protocol.run(makeUkf, {{"min_eigenvalue", 1e-2}});
  CHECK(strict.diverged);
  CHECK(strict.divergedAtStep == 1);
  // ... and the default run goes through.
  const auto normal = protocol.run(makeUkf);
  CHECK_FALSE(normal.diverged);
  CHECK(normal.health.notPositiveDefinite == 0);
}

TEST_CASE("UKF: parameters are read strictly and take effect", "[filters][UKF]") {
  testing::Protocol protocol("fourbar", testing::kCouplerGyro, 10, 1.0);
  CHECK_THROWS_AS(protocol.run(makeUkf, {{"alpah", 1e-3}}), mbobs::InputError);
  CHECK_THROWS_AS(protocol.run(makeUkf, {{"integrator", "rk4"}}), mbobs::InputError);
  CHECK_THROWS_AS(protocol.run(makeUkf, {{"alpha", 0.0}}), mbobs::InputError);
  CHECK_THROWS_AS(protocol.run(makeUkf, {{"kappa", -2.0}}), mbobs::InputError);
  CHECK_THROWS_AS(protocol.run(makeUkf, {{"trapezoidal_max_iterations", 0}}), mbobs::InputError);
  mbobs::filters::Ukf filter;
  filter.initialize(protocol.setup);
  const auto resolved = filter.resolvedParameters();
  CHECK(resolved.at("alpha").get<double>() == 1e-3);
  CHECK(resolved.at("beta").get<double>() == 2.0);
  CHECK(resolved.at("kappa").get<double>() == 0.0);
  CHECK(resolved.at("integrator").get<std::string>() == "trapezoidal");
  CHECK(resolved.at("transition_noise_zpp").get<double>() == Approx(0.0916297857));
  CHECK(filter.sigmaPoints().meanWeights()[1] == Approx(250000.0));
  const auto base = protocol.run(makeUkf, nlohmann::json::object(), true);
  for (const auto& parameters : {nlohmann::json{{"alpha", 0.1}}, nlohmann::json{{"beta", 0.0}},
                                 nlohmann::json{{"baumgarte_omega", 20.0}},
                                 nlohmann::json{{"transition_noise_zpp", 0.9}}}) {
    INFO(parameters.dump());
    const auto tuned = protocol.run(makeUkf, parameters, true);
    CHECK_FALSE(tuned.diverged);
    CHECK_FALSE((base.q.array() == tuned.q.array()).all());
  }
}

TEST_CASE("UKF: steps without readings only predict (multirate)", "[filters][UKF]") {
  testing::Protocol protocol("fivebar", testing::kCrankEncoders, 10, 2.0);
  // crank1 reads every step, crank2 every 5th step.
  for (std::size_t i = 0; i < protocol.measurements.size(); ++i)
    if ((i + 1) % 5 != 0) protocol.measurements[i].available[1] = false;
  const auto r = protocol.run(makeUkf);
  reportUkf("five-bar crank encoders, crank2 every 5th step, 2 s", r);
  CHECK_FALSE(r.diverged);
  CHECK(r.health.updates == static_cast<long>(protocol.measurements.size()));
  CHECK(r.filter.meanPosition() < r.uncorrected.meanPosition());
}

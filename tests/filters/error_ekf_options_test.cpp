// errorEKF's options beyond the reference: sequential (scalar) updates, DOFs left out of the
// error state, per-channel Mahalanobis gates; and its accuracy against the toolbox under Octave.
#include <cmath>

#include <catch2/catch.hpp>

#include "error_ekf.hpp"
#include "protocol.hpp"

namespace {
using mbobs::filters::ErrorEkf;
std::unique_ptr<mbobs::Filter> makeErrorEkf() { return std::make_unique<ErrorEkf>(); }

// Both cranks' encoders and both couplers' gyroscopes on the five-bar: 4 channels a step.
testing::Protocol fivebarFourChannels(double duration = 2.0) {
  return testing::Protocol("fivebar",
                           {{"encoder", {{"attach", "crank1"}}},
                            {"encoder", {{"attach", "crank2"}}},
                            {"gyroscope", {{"attach", "coupler1"}}},
                            {"gyroscope", {{"attach", "coupler2"}}}},
                           10, duration);
}
}  // namespace

TEST_CASE("errorEKF four-bar coupler gyro: mean over seeds 1..5 matches the toolbox (Octave) in magnitude",
          "[filters][errorEKF]") {
  // The toolbox under GNU Octave (one noise realisation): RMSE z 0.0464, zp 0.0257, zpp 0.470.
  double z = 0.0, zp = 0.0, zpp = 0.0, uncorrected = 0.0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    testing::Protocol protocol("fourbar", {{"gyroscope", {{"attach", "coupler"}}}}, seed);
    const auto r = protocol.run(makeErrorEkf);
    REQUIRE_FALSE(r.diverged);
    z += r.filter.meanPosition() / 5;
    zp += r.filter.meanVelocity() / 5;
    zpp += r.filter.meanAcceleration() / 5;
    uncorrected += r.uncorrected.meanPosition() / 5;
  }
  INFO("errorEKF mean RMSE z " << z << " zp " << zp << " zpp " << zpp << ", uncorrected z " << uncorrected);
  CHECK(z > 0.0464 / 3);
  CHECK(z < 0.0464 * 3);
  CHECK(zp < 0.0257 * 3);
  CHECK(zpp < 0.470 * 3);
  CHECK(z < uncorrected / 10);
}

TEST_CASE("errorEKF: sequential scalar updates give the batch estimate up to rounding", "[filters][errorEKF]") {
  auto protocol = fivebarFourChannels();
  const auto batch = protocol.run(makeErrorEkf, {}, true);
  const auto sequential = protocol.run(makeErrorEkf, {{"update", "sequential"}}, true);
  REQUIRE_FALSE(batch.diverged);
  REQUIRE_FALSE(sequential.diverged);
  // The update is linear in the error state: the two orders of processing differ by rounding,
  // which the multibody prediction then carries along (and the filter keeps bounded).
  const double difference = (batch.q - sequential.q).cwiseAbs().maxCoeff();
  INFO("largest coordinate difference over 2 s: " << difference);
  CHECK(difference < 1e-8);
  CHECK(std::abs(batch.nisMean - sequential.nisMean) < 1e-6 * batch.nisMean);
  CHECK(batch.health.updates == sequential.health.updates);
}

TEST_CASE("errorEKF: excluded DOFs leave the error state and follow the dynamics", "[filters][errorEKF]") {
  testing::Protocol encoder("fivebar", {{"encoder", {{"attach", "crank1"}}}}, 10, 2.0);
  const auto names = encoder.filterModel->coordinateNames();
  const auto& independent = encoder.filterModel->independentIndices();
  const std::string second = names[static_cast<std::size_t>(independent[1])];
  ErrorEkf filter;
  auto setup = encoder.setup;
  setup.parameters = {{"excluded_dofs", {second}}};
  filter.initialize(setup);
  CHECK(filter.covariance().rows() == 2);
  const auto layout = filter.layout();
  CHECK(layout.position == std::vector<int>{0, -1});
  CHECK(layout.velocity == std::vector<int>{1, -1});
  CHECK(filter.resolvedParameters()["excluded_dofs"] == nlohmann::json::array({second}));

  // An encoder on crank 1 reads z1 alone and P starts block-diagonal per DOF, so the error of
  // z2 never correlates with the readings: excluding it changes nothing, to the bit.
  const auto full = encoder.run(makeErrorEkf, {}, true);
  const auto reduced = encoder.run(makeErrorEkf, {{"excluded_dofs", {second}}}, true);
  REQUIRE_FALSE(reduced.diverged);
  CHECK(full.q == reduced.q);
  // A gyroscope on coupler 1 sees both DOFs: with z2 excluded the runs differ (and, z2 being
  // observable and wrong, the filter does worse: exclusion is for DOFs no sensor observes).
  testing::Protocol gyro("fivebar", {{"gyroscope", {{"attach", "coupler1"}}}}, 10, 2.0);
  const auto both = gyro.run(makeErrorEkf, {}, true);
  const auto one = gyro.run(makeErrorEkf, {{"excluded_dofs", {second}}}, true);
  REQUIRE_FALSE(one.diverged);
  CHECK((both.q - one.q).cwiseAbs().maxCoeff() > 1e-6);
  CHECK(both.filter.meanPosition() < one.filter.meanPosition());

  SECTION("names that are not DOFs are refused, naming the key") {
    ErrorEkf bad;
    setup.parameters = {{"excluded_dofs", {"no_such"}}};
    CHECK_THROWS_WITH(bad.initialize(setup), Catch::Contains("excluded_dofs/0") && Catch::Contains("no_such"));
    const int dependent = encoder.filterModel->dependentIndices()[0];
    setup.parameters = {{"excluded_dofs", {names[static_cast<std::size_t>(dependent)]}}};
    CHECK_THROWS_WITH(bad.initialize(setup), Catch::Contains("not an independent coordinate"));
    setup.parameters = {{"excluded_dofs", names[static_cast<std::size_t>(independent[0])]}};
    CHECK_THROWS_WITH(bad.initialize(setup), Catch::Contains("expected an array"));
    setup.parameters = {{"update", "scalar"}};
    CHECK_THROWS_WITH(bad.initialize(setup), Catch::Contains("\"batch\" or \"sequential\""));
    // The projected correction bypasses the independent velocities heading_velocity turns.
    setup.parameters = {{"correction", "projected"}, {"heading_velocity", {{"angle", "yaw"}}}};
    CHECK_THROWS_WITH(bad.initialize(setup), Catch::Contains("heading_velocity") && Catch::Contains("not supported together"));
    // The penalty is ALI3-P's: positive, and not with another formulation.
    setup.parameters = {{"penalty", -1.0}};
    CHECK_THROWS_WITH(bad.initialize(setup), Catch::Contains("penalty"));
    setup.parameters = {{"penalty", 1e10}, {"formulation", "matrixr"}};
    CHECK_THROWS_WITH(bad.initialize(setup), Catch::Contains("penalty") && Catch::Contains("matrixr"));
    // The transition's refresh paces the dynamic transition only.
    setup.parameters = {{"transition", "implicit"}};
    CHECK_THROWS_WITH(bad.initialize(setup), Catch::Contains("\"kinematic\", \"dynamic\" or \"exact\", got \"implicit\""));
    setup.parameters = {{"sensitivity_refresh_steps", 2}};
    CHECK_THROWS_WITH(bad.initialize(setup), Catch::Contains("sensitivity_refresh_steps") && Catch::Contains("quasi_static_dofs"));
    setup.parameters = {{"transition", "dynamic"}, {"sensitivity_refresh_steps", -3}};
    CHECK_THROWS_WITH(bad.initialize(setup), Catch::Contains("integer ≥ 1, got -3"));
  }
}

TEST_CASE("errorEKF: Mahalanobis gates reject readings and count them", "[filters][errorEKF]") {
  testing::Protocol protocol("fourbar", {{"gyroscope", {{"attach", "coupler"}}}}, 10, 1.0);
  const auto open = protocol.run(makeErrorEkf, {}, true);
  // The same run with no reading at any step.
  const auto readings = protocol.measurements;
  for (auto& m : protocol.measurements) m.available.setConstant(false);
  const auto blind = protocol.run(makeErrorEkf, {}, true);
  protocol.measurements = readings;
  const long total = static_cast<long>(protocol.measurements.size());
  for (const char* mode : {"batch", "sequential"}) {
    INFO("update " << mode);
    // A gate nobody passes: every reading rejected, the run of a filter without readings.
    protocol.setup.gateChi2 = Eigen::VectorXd::Constant(1, 1e-30);
    const auto closed = protocol.run(makeErrorEkf, {{"update", mode}}, true);
    CHECK(closed.health.gated == total);
    CHECK(closed.health.updates == 0);
    CHECK(closed.q == blind.q);
    // A gate everybody passes changes nothing.
    protocol.setup.gateChi2 = Eigen::VectorXd::Constant(1, 1e30);
    const auto wide = protocol.run(makeErrorEkf, {{"update", mode}}, true);
    CHECK(wide.health.gated == 0);
    if (std::string(mode) == "batch") CHECK(wide.q == open.q);
    // Tighter gates reject more; every reading is either applied or gated.
    long previous = -1;
    for (const double gate : {100.0, 3.84, 0.1, 1e-3}) {
      protocol.setup.gateChi2 = Eigen::VectorXd::Constant(1, gate);
      const auto r = protocol.run(makeErrorEkf, {{"update", mode}});
      INFO("gate " << gate << ": gated " << r.health.gated << " of " << total);
      CHECK(r.health.gated + r.health.updates == total);
      CHECK(r.health.gated >= previous);
      previous = r.health.gated;
    }
    CHECK(previous > 0);
  }
  protocol.setup.gateChi2 = Eigen::VectorXd::Constant(2, 3.84);
  ErrorEkf wrongSize;
  CHECK_THROWS_WITH(wrongSize.initialize(protocol.setup), Catch::Contains("2 entries for 1 channels"));
}

TEST_CASE("errorEKF: start_acceleration given follows an accurately started ALI3-P truth", "[filters][errorEKF]") {
  // No readings and no model error: the filter is its own multibody prediction. Against a truth
  // integrated by ALI3-P from the initial accelerations (simulateGroundTruth "ali3p"), the
  // "given" start reproduces it; the reference start (q̈ = 0 before the first step) leaves the
  // first-order error Δt/2·q̈₀ in the velocity that never decays.
  const auto model = testing::makeModel("fourbar");
  mbobs::SensorSet sensors;
  sensors.add(testing::makeSensor({"gyroscope", {{"attach", "coupler"}}}, *model));
  const auto truth = mbobs::simulateGroundTruth(*model, *model, 2.0, 5e-3, "ali3p");
  REQUIRE(truth.truth.q.rows() == 401);
  REQUIRE(truth.uncorrected.q.rows() == 401);
  REQUIRE(truth.truth.qpp.rows() == 401);
  const std::vector<mbobs::Measurement> none(static_cast<std::size_t>(truth.steps()),
                                             mbobs::Measurement(sensors.dimension()));
  const auto run = [&](const char* start) {
    const auto setup = mbobs::makeFilterSetup(*model, sensors, Eigen::VectorXd::Ones(1), 5e-3,
                                              {{"start_acceleration", start}});
    return mbobs::runEstimation(makeErrorEkf, setup, truth, none, {});
  };
  const auto given = run("given");
  const auto zero = run("zero");
  INFO("position RMSE against the truth: given " << given.filter.meanPosition() << ", zero "
                                                 << zero.filter.meanPosition());
  CHECK(given.filter.meanPosition() < 1e-8);
  CHECK(zero.filter.meanPosition() > 1e-4);
  CHECK(truth.uncorrected.q == truth.truth.q);
  mbobs::SensorSet other;
  CHECK_THROWS_WITH(mbobs::simulateGroundTruth(*model, *model, 0.1, 5e-3, "rk4"), Catch::Contains("rk4"));
}

TEST_CASE("errorEKF: on the four-bar, whose only force is gravity, the dynamic transition is the kinematic one",
          "[filters][errorEKF][transition]") {
  // K = C = 0 there, so A = [0 I; 0 0] and (I − Δt/2·A)⁻¹(I + Δt/2·A) = [I Δt·I; 0 I] exactly:
  // the same estimates up to the round-off of the full F P Fᵀ product against the block formula.
  testing::Protocol protocol("fourbar", {{"gyroscope", {{"attach", "coupler"}}}}, 10, 2.0);
  const auto kinematic = protocol.run(makeErrorEkf, {}, true);
  const auto dynamic = protocol.run(makeErrorEkf, {{"transition", "dynamic"}, {"sensitivity_refresh_steps", 3}}, true);
  REQUIRE_FALSE(dynamic.diverged);
  const double difference = (dynamic.q - kinematic.q).cwiseAbs().maxCoeff();
  INFO("largest difference of q over the 2 s: " << difference);
  CHECK(difference < 1e-9);
  ErrorEkf filter;
  auto setup = protocol.setup;
  setup.parameters = {{"transition", "dynamic"}};
  filter.initialize(setup);
  filter.step(protocol.measurements[0]);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Identity(2, 2);
  expected(0, 1) = setup.dt;
  CHECK((filter.transition() - expected).cwiseAbs().maxCoeff() < 1e-15);
  CHECK(filter.resolvedParameters().at("transition") == "dynamic");
  CHECK(filter.resolvedParameters().at("sensitivity_refresh_steps") == 1);
}

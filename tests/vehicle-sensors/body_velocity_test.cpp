// body_velocity: the velocity of a body point in the body's axes. Its Jacobians against central
// finite differences (every channel set, random offsets, random and rigid states), the readings
// of a body yawing at a known rate (a car's vx and vy at its centre and at an offset point), the
// plugin equal to the linked class, and the parameter errors.
#include <cmath>

#include <catch2/catch.hpp>

#include "body_velocity.hpp"
#include "mbobs/registry.hpp"
#include "support.hpp"

using namespace vehicle_sensor_test;
using Catch::Contains;
using nlohmann::json;
namespace s = mbobs::sensors;

namespace {
Eigen::Matrix3d yawRotation(double angle) {
  Eigen::Matrix3d R;
  R << std::cos(angle), -std::sin(angle), 0.0, std::sin(angle), std::cos(angle), 0.0, 0.0, 0.0, 1.0;
  return R;
}
}  // namespace

TEST_CASE("body_velocity: Jacobians match finite differences for every channel set") {
  const FreeBody model;
  std::mt19937 rng(303);
  const std::vector<json> sets = {json::array({"x"}), json::array({"y"}), json::array({"z"}),
                                  json::array({"x", "y"}), json::array({"z", "x"}), json::array({"x", "y", "z"})};
  for (const auto& channels : sets) {
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::Vector3d p = randomVector(rng, 2.0);
      const s::BodyVelocity sensor(model, {{"attach", "chassis"}, {"channels", channels},
                                           {"offset_m", {p.x(), p.y(), p.z()}}});
      REQUIRE(sensor.dimension() == static_cast<int>(channels.size()));
      const State st = trial % 2 ? randomState(rng) : randomRigidState(rng);
      const Jacobians a = analytic(sensor, st);
      const Jacobians fd = finiteDifferences(sensor, st);
      INFO(channels.dump());
      CHECK(relativeError(a.hq, fd.hq) < 1e-7);
      CHECK(relativeError(a.hqp, fd.hqp) < 1e-7);
      CHECK(a.hqpp.isZero(0.0));
      CHECK(fd.hqpp.isZero(0.0));
      CHECK_FALSE(sensor.dependsOnAcceleration());
    }
  }
}

TEST_CASE("body_velocity: a body yawing at a known rate reads its vx, vy in its own axes") {
  const FreeBody model;
  const s::BodyVelocity centre(model, {{"attach", "chassis"}, {"channels", {"x", "y", "z"}}});
  const s::BodyVelocity front(model, {{"attach", "chassis"}, {"channels", {"x", "y", "z"}},
                                      {"offset_m", {1.33, 0.4, 0.3}}});
  // Heading ψ = 0.7 rad, yaw rate r = 0.5 rad/s, velocity of r: 20 m/s forward and 1 m/s to the
  // left in body axes, 0.2 m/s climbing.
  const double psi = 0.7, r = 0.5;
  const Eigen::Matrix3d R = yawRotation(psi);
  const Eigen::Vector3d bodyVelocity(20.0, 1.0, 0.2);
  const State st = rigidState(Eigen::Vector3d(5.0, -3.0, 0.4), R, R * bodyVelocity, Eigen::Vector3d(0, 0, r),
                              Eigen::Vector3d(0.5, 2.0, 0.0), Eigen::Vector3d(0, 0, 0.1));
  const Eigen::VectorXd y = measure(centre, st);
  CHECK(y[0] == Approx(20.0).epsilon(1e-14));
  CHECK(y[1] == Approx(1.0).epsilon(1e-14));
  CHECK(y[2] == Approx(0.2).epsilon(1e-14));
  // At (a, b, c): v_P = v + Ω × p in body axes = (vx − r·b, vy + r·a, vz).
  const Eigen::VectorXd yp = measure(front, st);
  CHECK(yp[0] == Approx(20.0 - r * 0.4).epsilon(1e-14));
  CHECK(yp[1] == Approx(1.0 + r * 1.33).epsilon(1e-14));
  CHECK(yp[2] == Approx(0.2).epsilon(1e-14));
  // The default: x alone, σ 0.05 m/s, 100 Hz.
  const s::BodyVelocity vx(model, {{"attach", "chassis"}});
  CHECK(vx.dimension() == 1);
  CHECK(vx.channelNames() == std::vector<std::string>{"velocity_x"});
  CHECK(vx.unit() == "m/s");
  CHECK(vx.noiseStd()[0] == s::BodyVelocity::defaultSigma);
  CHECK(vx.samplePeriod() == 0.01);
  CHECK(measure(vx, st)[0] == Approx(20.0).epsilon(1e-14));
  CHECK(front.channelNames() == std::vector<std::string>{"velocity_x", "velocity_y", "velocity_z"});
  CHECK(front.unit() == "m/s, m/s, m/s");
}

TEST_CASE("body_velocity: the plugin is the linked class, σ per channel, parameter errors name the key") {
  const FreeBody model;
  const json p = {{"attach", "chassis"}, {"channels", {"y", "x"}}, {"offset_m", {0.5, 0.0, 0.2}},
                  {"sigma_velocity_m_s", {0.02, 0.1}}, {"period_s", 0.02}};
  const s::BodyVelocity linked(model, p);
  const auto plugin = mbobs::PluginRegistry::instance().createSensor("body_velocity", model, p);
  std::mt19937 rng(5);
  const State st = randomRigidState(rng);
  CHECK(measure(*plugin, st) == measure(linked, st));
  CHECK(plugin->noiseStd() == linked.noiseStd());
  // Channels in the order x, y, z whatever the order given; σ one per selected channel in that order.
  CHECK(linked.channelNames() == std::vector<std::string>{"velocity_x", "velocity_y"});
  CHECK(linked.noiseStd() == Eigen::Vector2d(0.02, 0.1));
  CHECK(linked.samplePeriod() == 0.02);
  auto error = [&](const json& j) { return inputErrorOf([&] { s::BodyVelocity sensor(model, j); }); };
  CHECK_THAT(error(json::object()), Contains("sensor 'body_velocity'/attach: missing required key"));
  CHECK_THAT(error({{"attach", "chasis"}}), Contains("did you mean 'chassis'?"));
  CHECK_THAT(error({{"attach", "chassis"}, {"channels", {"w"}}}), Contains("unknown channel 'w'; channels: x, y, z"));
  CHECK_THAT(error({{"attach", "chassis"}, {"channels", {"x", "x"}}}), Contains("channel 'x' given twice"));
  CHECK_THAT(error({{"attach", "chassis"}, {"ofset_m", {0, 0, 0}}}), Contains("did you mean 'offset_m'?"));
  CHECK_THAT(error({{"attach", "chassis"}, {"offset_m", {0, 0}}}), Contains("offset_m: expected 3 numbers, got 2"));
  CHECK_THAT(error({{"attach", "chassis"}, {"sigma_velocity_m_s", -1}}),
             Contains("sigma_velocity_m_s: expected a non-negative number"));
  CHECK_THAT(error({{"attach", "chassis"}, {"sigma_velocity_m_s", {0.1, 0.1}}}),
             Contains("sigma_velocity_m_s: expected 1 numbers, got 2"));
  CHECK_THAT(error({{"attach", "chassis"}, {"channels", {"x", "y"}}, {"sigma_velocity_m_s", {0.1, -0.1}}}),
             Contains("sigma_velocity_m_s/1: expected a non-negative number"));
  CHECK_THAT(error({{"attach", "chassis"}, {"sigma_velocity_m_s", "small"}}),
             Contains("sigma_velocity_m_s: expected a number or one number per channel (1), got \"small\""));
  CHECK_THAT(error({{"attach", "chassis"}, {"period_s", -0.01}}), Contains("period_s: expected a non-negative number"));
}

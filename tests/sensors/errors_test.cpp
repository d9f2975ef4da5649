// Parameter errors: every message is an InputError that names the sensor.
#include <catch2/catch.hpp>

#include "accelerometer.hpp"
#include "accelerometer_3pt.hpp"
#include "angle.hpp"
#include "encoder.hpp"
#include "fourbar.hpp"
#include "gyroscope.hpp"
#include "sensor_test_support.hpp"
#include "velocity.hpp"

using namespace sensor_test;
using nlohmann::json;
using Catch::Contains;
namespace s = mbobs::sensors;

namespace {
template <class T>
std::string messageOf(const mbobs::Model& model, const json& parameters) {
  try {
    make<T>(model, parameters);
  } catch (const mbobs::InputError& e) {
    return e.what();
  }
  FAIL("no InputError for " << parameters.dump());
  return {};
}
}  // namespace

TEST_CASE("sensor parameters: unknown body lists the bodies and suggests the nearest") {
  const mbobs::models::FourBar model;
  const std::string m = messageOf<s::Gyroscope>(model, {{"attach", "couplr"}});
  CHECK_THAT(m, Contains("gyroscope:couplr"));
  CHECK_THAT(m, Contains("crank, coupler, rocker"));
  CHECK_THAT(m, Contains("did you mean 'coupler'"));
  CHECK_THAT(messageOf<s::Accelerometer>(model, {{"attach", "wheel"}}),
             Contains("accelerometer:wheel"));
  CHECK_THAT(messageOf<s::Angle>(model, {{"attach", "wheel"}}), Contains("crank, coupler, rocker"));
  // A coordinate is not a body for the planar sensors.
  CHECK_THAT(messageOf<s::Gyroscope>(model, {{"attach", "theta"}}), Contains("no body 'theta'"));
}

TEST_CASE("sensor parameters: encoder and velocity take a coordinate or a body with an angle") {
  const mbobs::models::FourBar model;
  CHECK(make<s::Encoder>(model, {{"attach", "x2"}})->name() == "encoder:x2");
  CHECK(dynamic_cast<s::Encoder&>(*make<s::Encoder>(model, {{"attach", "crank"}}))
            .coordinateIndex() == 4);
  CHECK(dynamic_cast<s::Velocity&>(*make<s::Velocity>(model, {{"attach", "y1"}}))
            .coordinateIndex() == 1);
  const std::string noAngle = messageOf<s::Encoder>(model, {{"attach", "coupler"}});
  CHECK_THAT(noAngle, Contains("encoder:coupler"));
  CHECK_THAT(noAngle, Contains("no angle coordinate"));
  const std::string unknown = messageOf<s::Velocity>(model, {{"attach", "thetta"}});
  CHECK_THAT(unknown, Contains("velocity:thetta"));
  CHECK_THAT(unknown, Contains("x1, y1, x2, y2, theta"));
  CHECK_THAT(unknown, Contains("crank, coupler, rocker"));
  CHECK_THAT(unknown, Contains("did you mean 'theta'"));
}

TEST_CASE("sensor parameters: unknown keys are rejected with a suggestion") {
  const mbobs::models::FourBar model;
  const std::string m = messageOf<s::Gyroscope>(model, {{"attach", "crank"}, {"sigm", 0.1}});
  CHECK_THAT(m, Contains("gyroscope:crank"));
  CHECK_THAT(m, Contains("unknown key 'sigm'"));
  CHECK_THAT(m, Contains("did you mean 'sigma'"));
  CHECK_THAT(messageOf<s::Accelerometer>(model, {{"attach", "crank"}, {"position", {2, 0}}}),
             Contains("did you mean 'position_m'"));
  CHECK_THAT(messageOf<s::Accelerometer>(model, {{"attach", "crank"}, {"axis_angel_rad", 1.0}}),
             Contains("did you mean 'axis_angle_rad'"));
  CHECK_THAT(messageOf<s::Accelerometer>(model, {{"attach", "crank"}, {"gravity_m_s", {0, -9.8}}}),
             Contains("did you mean 'gravity_m_s2'"));
  // The accelerometer's keys are not valid for the other sensors.
  CHECK_THAT(messageOf<s::Encoder>(model, {{"attach", "theta"}, {"position_m", {2, 0}}}),
             Contains("unknown key 'position_m'"));
  CHECK_THAT(messageOf<s::Velocity>(model, {{"attach", "theta"}, {"period", 0.1}}),
             Contains("did you mean 'period_s'"));
}

TEST_CASE("sensor parameters: values are checked") {
  const mbobs::models::FourBar model;
  const std::string m = messageOf<s::Gyroscope>(model, {{"attach", "crank"}, {"sigma", -0.1}});
  CHECK_THAT(m, Contains("gyroscope:crank"));
  CHECK_THAT(m, Contains("sigma"));
  CHECK_THAT(m, Contains("non-negative"));
  CHECK_THAT(messageOf<s::Encoder>(model, {{"attach", "theta"}, {"sigma", -1}}),
             Contains("encoder:theta"));
  CHECK_THAT(messageOf<s::Angle>(model, {{"attach", "crank"}, {"period_s", -0.01}}),
             Contains("period_s"));
  CHECK_THAT(messageOf<s::Velocity>(model, {{"attach", "crank"}, {"sigma", "big"}}),
             Contains("expected a number"));
  CHECK_THAT(messageOf<s::Accelerometer>(model, {{"attach", "crank"}, {"position_m", {2, 0, 1}}}),
             Contains("expected 2 numbers"));
  CHECK_THAT(messageOf<s::Accelerometer>(model, {{"attach", "crank"}, {"gravity_m_s2", 9.81}}),
             Contains("accelerometer:crank"));
  CHECK_THAT(messageOf<s::Accelerometer>(model, {{"attach", "crank"}, {"axis_angle_rad", "pi"}}),
             Contains("axis_angle_rad"));
  // attach: required, a non-empty string.
  const std::string missing = messageOf<s::Gyroscope>(model, json::object());
  CHECK_THAT(missing, Contains("sensor 'gyroscope'"));
  CHECK_THAT(missing, Contains("attach"));
  CHECK_THAT(missing, Contains("crank, coupler, rocker"));
  CHECK_THAT(messageOf<s::Encoder>(model, json::object()), Contains("theta"));
  CHECK_THAT(messageOf<s::Gyroscope>(model, {{"attach", 3}}), Contains("expected a string"));
  CHECK_THAT(messageOf<s::Gyroscope>(model, {{"attach", ""}}), Contains("must not be empty"));
  CHECK_THAT(messageOf<s::Gyroscope>(model, json::array()), Contains("expected an object"));
}

TEST_CASE("sensor parameters: the three-point accelerometer's points and Jacobian rule") {
  const mbobs::models::FourBar model;
  const auto rocker = messageOf<s::Accelerometer3pt>(model, {{"attach", "crank"}, {"point_body", "rocker"}});
  CHECK_THAT(rocker, Contains("accelerometer_3pt:crank"));
  CHECK_THAT(rocker, Contains("/point: the second point of body 'rocker' is fixed to the ground"));
  CHECK_THAT(messageOf<s::Accelerometer3pt>(model, {{"attach", "crank"}, {"point", "third"}}),
             Contains("/point: expected \"first\" or \"second\""));
  CHECK_THAT(messageOf<s::Accelerometer3pt>(model, {{"attach", "crank"}, {"point_body", "copler"}}),
             Contains("/point_body:"));
  CHECK_THAT(messageOf<s::Accelerometer3pt>(model, {{"attach", "crank"}, {"jacobian", "toolbox"}}),
             Contains("/jacobian: expected \"exact\" or \"reference\""));
  CHECK_THAT(messageOf<s::Accelerometer3pt>(model, {{"attach", "crank"}, {"position_m", {1, 0}}}),
             Contains("position_m"));
}

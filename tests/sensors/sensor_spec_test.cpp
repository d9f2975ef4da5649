// parseSensorSpec: the command-line form <plugin>:<attach>[:key=value,...].
#include <catch2/catch.hpp>

#include "fourbar.hpp"
#include "gyroscope.hpp"
#include "accelerometer.hpp"
#include "mbobs/sensor_spec.hpp"

using nlohmann::json;
using mbobs::parseSensorSpec;

TEST_CASE("parseSensorSpec: plugin and attachment") {
  const auto spec = parseSensorSpec("gyroscope:coupler");
  CHECK(spec.plugin == "gyroscope");
  CHECK(spec.parameters == json{{"attach", "coupler"}});
  CHECK(parseSensorSpec("  encoder : theta ").parameters == json{{"attach", "theta"}});
  CHECK(parseSensorSpec("  encoder : theta ").plugin == "encoder");
}

TEST_CASE("parseSensorSpec: key=value list with typed values") {
  const auto spec = parseSensorSpec("gyroscope:coupler:sigma=0.01,period_s=0.02");
  CHECK(spec.plugin == "gyroscope");
  CHECK(spec.parameters == json{{"attach", "coupler"}, {"sigma", 0.01}, {"period_s", 0.02}});
  CHECK(spec.parameters["sigma"].is_number_float());

  const auto accel = parseSensorSpec(
      "accelerometer:crank: position_m = [2, 0] , axis_angle_rad=1.5707963267948966,"
      "gravity_m_s2=[0,-9.80665]");
  CHECK(accel.parameters["position_m"] == json::array({2, 0}));
  CHECK(accel.parameters["axis_angle_rad"].get<double>() == 1.5707963267948966);
  CHECK(accel.parameters["gravity_m_s2"] == json::array({0, -9.80665}));

  const auto mixed = parseSensorSpec("x:y:a=3,b=-2.5e-3,c=+4,d=true,e=false,f=hello,g=1e3");
  CHECK(mixed.parameters["a"] == 3);
  CHECK(mixed.parameters["a"].is_number_integer());
  CHECK(mixed.parameters["b"].get<double>() == -2.5e-3);
  CHECK(mixed.parameters["c"] == 4);
  CHECK(mixed.parameters["d"] == true);
  CHECK(mixed.parameters["e"] == false);
  CHECK(mixed.parameters["f"] == "hello");
  CHECK(mixed.parameters["g"].get<double>() == 1000.0);
  // Not a finite number: kept as a string for the plugin to reject.
  CHECK(parseSensorSpec("x:y:a=inf").parameters["a"] == "inf");
  CHECK(parseSensorSpec("x:y:a=1.5.2").parameters["a"] == "1.5.2");
}

TEST_CASE("parseSensorSpec: the result builds the sensor") {
  const mbobs::models::FourBar model;
  const auto spec = parseSensorSpec("gyroscope:coupler:sigma=0.01,period_s=1");
  const mbobs::sensors::Gyroscope gyro(model, spec.parameters);
  CHECK(gyro.name() == "gyroscope:coupler");
  CHECK(gyro.noiseStd()[0] == 0.01);
  CHECK(gyro.samplePeriod() == 1.0);
  const auto a = parseSensorSpec("accelerometer:crank:position_m=[2,0],axis_angle_rad=0.5");
  const mbobs::sensors::Accelerometer accel(model, a.parameters);
  CHECK(accel.position() == Eigen::Vector2d(2.0, 0.0));
  CHECK(accel.axisAngle() == 0.5);
  CHECK(accel.gravity() == Eigen::Vector2d(0.0, -9.81));
  // A bad key reaches the plugin, which names the sensor.
  CHECK_THROWS_WITH(mbobs::sensors::Gyroscope(model, parseSensorSpec("gyroscope:crank:sgma=1").parameters),
                    Catch::Contains("did you mean 'sigma'"));
}

TEST_CASE("parseSensorSpec: malformed specs are InputErrors quoting the text") {
  const char* bad[] = {
      "",
      "   ",
      "gyroscope",
      ":coupler",
      "gyroscope:",
      "gyroscope: ",
      "gyroscope:coupler:",
      "gyroscope:coupler:sigma",
      "gyroscope:coupler:=1",
      "gyroscope:coupler:sigma=",
      "gyroscope:coupler:sigma=1,,period_s=2",
      "gyroscope:coupler:sigma=1,",
      "gyroscope:coupler:sigma=1,sigma=2",
      "gyroscope:coupler:attach=crank",
      "gyroscope:coupler:sigma=1:period_s=2",
      "gyroscope:coupler:sig ma=1",
      "accelerometer:crank:position_m=[2,0",
      "accelerometer:crank:position_m=2,0]",
      "accelerometer:crank:position_m=[2,]",
      "accelerometer:crank:position_m=[2,0]x",
      "gyroscope:sigma=0.1",
  };
  for (const char* text : bad) {
    INFO("spec '" << text << "'");
    CHECK_THROWS_AS(parseSensorSpec(text), mbobs::InputError);
    CHECK_THROWS_WITH(parseSensorSpec(text), Catch::Contains("sensor spec '" + std::string(text) + "'"));
  }
  CHECK_THROWS_WITH(parseSensorSpec("gyroscope:coupler:sigma=1:period_s=2"),
                    Catch::Contains("separate parameters with ','"));
  CHECK_THROWS_WITH(parseSensorSpec("gyroscope"), Catch::Contains("<plugin>:<attach>"));
}

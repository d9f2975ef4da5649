// Known readings: a gyroscope on a body turning at a known rate, an accelerometer at rest and on
// a rotating body, GPS position/velocity/course of a moving antenna, the course wrap and its
// speed threshold, outage windows, the Hall pulse count, and all of them through the protocol's
// measurement synthesis.
#include <cmath>
#include <numbers>

#include <catch2/catch.hpp>
#include <Eigen/Geometry>

#include "gps.hpp"
#include "imu.hpp"
#include "mbobs/estimation.hpp"
#include "mbobs/sensor_set.hpp"
#include "support.hpp"
#include "wheel_encoder.hpp"

using namespace vehicle_sensor_test;
using nlohmann::json;
namespace s = mbobs::sensors;
using Availability = Eigen::Array<bool, Eigen::Dynamic, 1>;

namespace {
constexpr double pi = std::numbers::pi;

Eigen::Matrix3d rotationZ(double angle) {
  Eigen::Matrix3d R;
  R << std::cos(angle), -std::sin(angle), 0.0, std::sin(angle), std::cos(angle), 0.0, 0.0, 0.0, 1.0;
  return R;
}

bool close(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double tolerance = 1e-12) {
  return (a - b).cwiseAbs().maxCoeff() <= tolerance * (1.0 + b.cwiseAbs().maxCoeff());
}
}  // namespace

TEST_CASE("imu: the gyroscope reads the body-axis angular velocity of a rigid rotation") {
  const FreeBody model;
  const s::Imu gyro(model, {{"attach", "chassis"}, {"channels", {"angular_velocity"}}});
  const s::Imu biased(model, {{"attach", "chassis"},
                              {"channels", {"angular_velocity"}},
                              {"gyroscope_bias_rad_s", {0.01, -0.02, 0.005}}});
  std::mt19937 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix3d R = randomRotation(rng);
    const Eigen::Vector3d omega = randomVector(rng, 2.0);  // global frame
    const State st = rigidState(randomVector(rng, 20.0), R, randomVector(rng, 10.0), omega,
                                randomVector(rng, 5.0), randomVector(rng, 5.0));
    const Eigen::Vector3d expected = R.transpose() * omega;  // (ω·u, ω·v, ω·w)
    CHECK(close(measure(gyro, st), expected));
    CHECK(close(measure(biased, st), expected + Eigen::Vector3d(0.01, -0.02, 0.005)));
  }
  // A yaw rate of 0.5 rad/s about the vertical on a level body reads (0, 0, 0.5).
  const State yaw = rigidState(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(),
                               Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.5),
                               Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  CHECK(close(measure(gyro, yaw), Eigen::Vector3d(0.0, 0.0, 0.5)));
}

TEST_CASE("imu: the accelerometer reads +g upward at rest") {
  const FreeBody model;
  const s::Imu imu(model, {{"attach", "chassis"}, {"position_m", {1.2, -0.3, 0.4}}});
  const State level = rigidState(Eigen::Vector3d(3, 4, 0.5), Eigen::Matrix3d::Identity(),
                                 Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                 Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  Eigen::VectorXd expected(6);
  expected << 0.0, 0.0, 9.81, 0.0, 0.0, 0.0;
  CHECK(close(measure(imu, level), expected));

  // Tilted at rest: the body-axis components of (0, 0, +g); upside down: −g along w.
  std::mt19937 rng(8);
  const Eigen::Matrix3d R = randomRotation(rng);
  const State tilted = rigidState(Eigen::Vector3d::Zero(), R, Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d::Zero());
  CHECK(close(measure(imu, tilted).head<3>(), R.transpose() * Eigen::Vector3d(0, 0, 9.81)));
  Eigen::Matrix3d flipped = Eigen::Matrix3d::Identity();
  flipped(1, 1) = flipped(2, 2) = -1.0;  // rolled by π about x
  const State upsideDown = rigidState(Eigen::Vector3d::Zero(), flipped, Eigen::Vector3d::Zero(),
                                      Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                      Eigen::Vector3d::Zero());
  CHECK(close(measure(imu, upsideDown).head<3>(), Eigen::Vector3d(0, 0, -9.81)));

  // gravity_m_s2 and the bias.
  const s::Imu other(model, {{"attach", "chassis"},
                             {"channels", "acceleration"},
                             {"gravity_m_s2", 9.80665},
                             {"accelerometer_bias_m_s2", {0.1, 0.2, -0.3}}});
  CHECK(other.dimension() == 3);
  CHECK(close(measure(other, level), Eigen::Vector3d(0.1, 0.2, 9.80665 - 0.3)));
}

TEST_CASE("imu: centripetal and Euler accelerations of a point on a rotating body") {
  const FreeBody model;
  // Level body turning about the vertical through r at Ω = 2 rad/s; the unit 1.5 m ahead of r
  // feels −Ω²·1.5 = −6 m/s² along u (towards the axis), and +g along w.
  const s::Imu ahead(model, {{"attach", "chassis"}, {"position_m", {1.5, 0.0, 0.0}}});
  const double Omega = 2.0;
  for (const double heading : {0.0, 0.7, -2.5}) {
    const State turning = rigidState(Eigen::Vector3d(10, -4, 0.3), rotationZ(heading),
                                     Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, Omega),
                                     Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    Eigen::VectorXd expected(6);
    expected << -Omega * Omega * 1.5, 0.0, 9.81, 0.0, 0.0, Omega;
    CHECK(close(measure(ahead, turning), expected));
  }
  // A general rigid motion: f = Rᵀ(r̈ + α×ρ + ω×(ω×ρ) − g), ρ = R·p.
  std::mt19937 rng(9);
  const Eigen::Vector3d p(0.8, -0.5, 0.3);
  const s::Imu imu(model, {{"attach", "chassis"}, {"position_m", {p.x(), p.y(), p.z()}},
                           {"channels", {"acceleration"}}});
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix3d R = randomRotation(rng);
    const Eigen::Vector3d omega = randomVector(rng, 2.0), alpha = randomVector(rng, 3.0);
    const Eigen::Vector3d rpp = randomVector(rng, 6.0);
    const State st = rigidState(randomVector(rng, 20.0), R, randomVector(rng, 10.0), omega, rpp,
                                alpha);
    const Eigen::Vector3d rho = R * p;
    const Eigen::Vector3d a = rpp + alpha.cross(rho) + omega.cross(omega.cross(rho));
    CHECK(close(measure(imu, st), R.transpose() * (a - Eigen::Vector3d(0, 0, -9.81))));
  }
}

TEST_CASE("gps: position, velocity and course of the antenna") {
  const FreeBody model;
  const Eigen::Vector3d p(1.1, 0.2, 1.4);
  const s::Gps gps(model, {{"attach", "chassis"}, {"antenna_m", {p.x(), p.y(), p.z()}}});
  REQUIRE(gps.dimension() == 5);
  CHECK(gps.unit() == "m, m, m/s, m/s, rad");
  CHECK(gps.channelNames() == std::vector<std::string>{"position_east", "position_north",
                                                       "velocity_east", "velocity_north",
                                                       "course"});
  std::mt19937 rng(10);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix3d R = randomRotation(rng);
    const Eigen::Vector3d r = randomVector(rng, 100.0), rp = randomVector(rng, 20.0);
    const Eigen::Vector3d omega = randomVector(rng, 1.0);
    const State st = rigidState(r, R, rp, omega, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    const Eigen::Vector3d position = r + R * p;
    const Eigen::Vector3d velocity = rp + omega.cross(R * p);
    Eigen::VectorXd expected(5);
    expected << position.x(), position.y(), velocity.x(), velocity.y(),
        std::atan2(velocity.y(), velocity.x());
    CHECK(close(measure(gps, st), expected));
  }
  // ISO course: east 0, north +π/2, west π (not −π), south −π/2.
  const s::Gps course(model, {{"attach", "chassis"}, {"channels", {"velocity", "course"}}});
  const std::pair<Eigen::Vector3d, double> cases[] = {{Eigen::Vector3d(10, 0, 0), 0.0},
                                                      {Eigen::Vector3d(0, 10, 0), pi / 2},
                                                      {Eigen::Vector3d(-10, 0, 0), pi},
                                                      {Eigen::Vector3d(0, -10, 0), -pi / 2},
                                                      {Eigen::Vector3d(5, 5, 3), pi / 4}};
  for (const auto& [velocity, expected] : cases) {
    const State st = rigidState(Eigen::Vector3d::Zero(), rotationZ(1.0), velocity,
                                Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                Eigen::Vector3d::Zero());
    CHECK(measure(course, st)[2] == Approx(expected).margin(1e-15));
  }
}

TEST_CASE("gps: the course innovation is wrapped onto the circle, the other channels are not") {
  const FreeBody model;
  const s::Gps gps(model, {{"attach", "chassis"}});
  Eigen::VectorXd measured(5), predicted(5), nu(5);
  measured << 10.0, -10.0, 30.0, 0.0, 3.1;
  predicted << -10.0, 10.0, -30.0, 0.0, -3.1;
  gps.innovation(measured, predicted, nu);
  CHECK(nu[0] == 20.0);
  CHECK(nu[1] == -20.0);
  CHECK(nu[2] == 60.0);
  CHECK(nu[4] == Approx(6.2 - 2 * pi).epsilon(1e-12));
  CHECK(nu[4] == Approx(-0.0831853).epsilon(1e-6));
  gps.innovation(predicted, measured, nu);
  CHECK(nu[4] == Approx(2 * pi - 6.2).epsilon(1e-12));
  // The ends of the interval: +π stays, −π becomes +π; many turns away wraps too.
  const auto courseInnovation = [&](double m, double p) {
    measured[4] = m;
    predicted[4] = p;
    gps.innovation(measured, predicted, nu);
    return nu[4];
  };
  CHECK(courseInnovation(pi, 0.0) == pi);
  CHECK(courseInnovation(-pi, 0.0) == pi);
  CHECK(courseInnovation(0.1 + 14 * pi, 0.0) == Approx(0.1).epsilon(1e-9));
  CHECK(courseInnovation(0.25, 0.5) == Approx(-0.25).epsilon(1e-15));
  CHECK(std::isnan(courseInnovation(std::nan(""), 0.0)));
  // Position-only receiver: plain differences.
  const s::Gps position(model, {{"attach", "chassis"}, {"channels", "position"}});
  Eigen::VectorXd a(2), b(2), d(2);
  a << 3.1, 7.0;
  b << -3.1, -7.0;
  position.innovation(a, b, d);
  CHECK(d[0] == Approx(6.2));
  CHECK(d[1] == 14.0);
}

TEST_CASE("gps: the course is withheld below the speed threshold of the reading") {
  const FreeBody model;
  const s::Gps gps(model, {{"attach", "chassis"}});
  CHECK(gps.courseMinSpeed() == 2.0);
  const auto finish = [&](double vx, double vy, double courseValue, bool velocityAvailable = true) {
    Eigen::VectorXd y(5);
    y << 1.0, 2.0, vx, vy, courseValue;
    Availability available = Availability::Constant(5, true);
    available[2] = available[3] = velocityAvailable;
    gps.finishReading(y, available);
    CHECK(available[0]);
    CHECK(available[1]);
    CHECK(y[0] == 1.0);
    CHECK(y[1] == 2.0);
    CHECK((y[2] == vx || std::isnan(vx)));
    return std::make_pair(bool(available[4]), y[4]);
  };
  CHECK_FALSE(finish(1.0, 1.0, 0.8).first);   // 1.41 m/s
  CHECK_FALSE(finish(0.0, 0.0, 0.0).first);
  CHECK_FALSE(finish(1.99, 0.0, 0.0).first);
  CHECK(finish(2.0, 0.0, 0.0).first);         // "below" is strict
  CHECK(finish(-1.5, 1.5, 2.3).first);        // 2.12 m/s
  CHECK_FALSE(finish(30.0, 0.0, 0.0, false).first);  // no velocity in the reading, no course
  CHECK_FALSE(finish(std::nan(""), 30.0, 0.0).first);
  // A reported course is wrapped into (−π, π].
  const auto wrapped = finish(-20.0, 0.1, pi + 0.05);
  CHECK(wrapped.first);
  CHECK(wrapped.second == Approx(-pi + 0.05).epsilon(1e-12));

  const s::Gps always(model, {{"attach", "chassis"}, {"course_min_speed_m_s", 0.0}});
  Eigen::VectorXd y = Eigen::VectorXd::Zero(5);
  Availability available = Availability::Constant(5, true);
  always.finishReading(y, available);
  CHECK(available.all());
  const s::Gps fussy(model, {{"attach", "chassis"}, {"course_min_speed_m_s", 5.0}});
  y << 0, 0, 4.0, 2.9, 0.6;  // 4.92 m/s
  fussy.finishReading(y, available);
  CHECK_FALSE(available[4]);

  // Without course, finishReading leaves everything as it is.
  const s::Gps noCourse(model, {{"attach", "chassis"}, {"channels", {"position", "velocity"}}});
  Eigen::VectorXd y4(4);
  y4 << 1, 2, 0, 0;
  Availability a4 = Availability::Constant(4, true);
  noCourse.finishReading(y4, a4);
  CHECK(a4.all());
  CHECK(y4 == Eigen::Vector4d(1, 2, 0, 0));
}

TEST_CASE("gps: outage windows") {
  const FreeBody model;
  const s::Gps none(model, {{"attach", "chassis"}});
  CHECK(none.readsAt(0.0));
  CHECK(none.readsAt(1e9));
  // Given out of order, touching windows allowed.
  const s::Gps gps(model, {{"attach", "chassis"},
                           {"outages_s", {{10.0, 12.5}, {2.0, 3.0}, {3.0, 4.0}}}});
  REQUIRE(gps.outages().windows().size() == 3);
  CHECK(gps.outages().windows()[0].first == 2.0);
  const std::pair<double, bool> cases[] = {{0.0, true},   {1.999, true}, {2.0, false},
                                           {2.5, false},  {3.0, false},  {3.999, false},
                                           {4.0, true},   {9.99, true},  {10.0, false},
                                           {12.49, false}, {12.5, true}, {100.0, true}};
  for (const auto& [t, reads] : cases) {
    INFO("t = " << t);
    CHECK(gps.readsAt(t) == reads);
  }
}

TEST_CASE("wheel_encoder: the Hall pulse counter rounds down to whole pulses") {
  const FreeBody model;
  const s::WheelEncoder encoder(model, {{"attach", "wheel_angle_rl"}});
  CHECK(encoder.name() == "wheel_encoder:wheel_angle_rl");
  CHECK(encoder.unit() == "rad");
  CHECK(encoder.pulsesPerRevolution() == 48);
  const double quantum = 2 * pi / 48;
  CHECK(encoder.quantum() == Approx(quantum).epsilon(1e-15));
  CHECK(encoder.noiseStd()[0] == Approx(quantum / std::sqrt(12.0)).epsilon(1e-15));
  CHECK(encoder.noiseStd()[0] == Approx(0.0377874).epsilon(1e-5));
  CHECK(encoder.samplePeriod() == 0.01);

  std::mt19937 rng(11);
  State st = randomState(rng);
  st.q[2] = 1.0;
  // h is the mean reading, half a pulse below the coordinate.
  CHECK(measure(encoder, st)[0] == Approx(1.0 - quantum / 2).epsilon(1e-15));
  // The device's count of a wheel at `angle`: h, then the quantization.
  const auto count = [&](double angle) {
    Eigen::VectorXd y(1);
    st.q[2] = angle;
    y[0] = measure(encoder, st)[0];
    Availability available = Availability::Constant(1, true);
    encoder.finishReading(y, available);
    CHECK(available[0]);
    return y[0];
  };
  CHECK(count(1.0) == Approx(7 * quantum).epsilon(1e-15));     // 1.0 / 0.1309 = 7.64
  CHECK(count(0.01) == 0.0);
  CHECK(count(-0.01) == Approx(-quantum).epsilon(1e-15));     // the count falls going back
  CHECK(count(-1.0) == Approx(-8 * quantum).epsilon(1e-15));
  CHECK(count(100.0) == Approx(763 * quantum).epsilon(1e-15));  // 763.94 pulses
  // Every count is a whole multiple of Δ, at most one Δ below the angle.
  std::uniform_real_distribution<double> uniform(-200.0, 200.0);
  for (int i = 0; i < 1000; ++i) {
    const double angle = uniform(rng);
    const double reading = count(angle);
    const double pulses = reading / quantum;
    CHECK(std::abs(pulses - std::round(pulses)) < 1e-9);
    CHECK(reading <= angle);
    CHECK(angle - reading < quantum);
  }
  // Another resolution, and a sigma that is given.
  const s::WheelEncoder fine(model, {{"attach", "wheel_angle_fl"},
                                     {"pulses_per_revolution", 1000},
                                     {"sigma", 0.001},
                                     {"period_s", 0.0}});
  CHECK(fine.quantum() == Approx(2 * pi / 1000));
  CHECK(fine.noiseStd()[0] == 0.001);
  CHECK(fine.samplePeriod() == 0.0);
  CHECK(fine.coordinateIndex() == 0);
}

TEST_CASE("spatial sensors: defaults, names, units") {
  const FreeBody model;
  const s::Imu imu(model, {{"attach", "chassis"}});
  CHECK(imu.name() == "imu:chassis");
  CHECK(imu.dimension() == 6);
  CHECK(imu.unit() == "m/s^2, m/s^2, m/s^2, rad/s, rad/s, rad/s");
  CHECK(imu.samplePeriod() == 0.01);
  CHECK(imu.gravity() == 9.81);
  CHECK(imu.position() == Eigen::Vector3d::Zero());
  Eigen::VectorXd sigma(6);
  sigma << 0.02, 0.02, 0.02, 1e-3, 1e-3, 1e-3;
  CHECK(imu.noiseStd() == sigma);
  CHECK(imu.dependsOnAcceleration());
  CHECK(imu.channelNames().front() == "acceleration_x");
  CHECK(imu.channelNames().back() == "angular_velocity_z");
  const s::Imu gyro(model, {{"attach", "chassis"}, {"channels", "angular_velocity"},
                            {"sigma_angular_velocity_rad_s", 0.004}});
  CHECK(gyro.unit() == "rad/s");
  CHECK_FALSE(gyro.dependsOnAcceleration());
  CHECK(gyro.noiseStd() == Eigen::Vector3d::Constant(0.004));

  const s::Gps gps(model, {{"attach", "chassis"}});
  CHECK(gps.name() == "gps:chassis");
  CHECK(gps.samplePeriod() == 0.02);
  CHECK_FALSE(gps.dependsOnAcceleration());
  Eigen::VectorXd gpsSigma(5);
  gpsSigma << 2.0, 2.0, 0.1, 0.1, pi / 180;
  CHECK(close(gps.noiseStd(), gpsSigma, 1e-15));
  const s::Gps vc(model, {{"attach", "chassis"},
                          {"channels", {"course", "velocity"}},
                          {"sigma_velocity_m_s", 0.05},
                          {"sigma_course_rad", 0.01}});
  CHECK(vc.velocityRow() == 0);
  CHECK(vc.courseRow() == 2);
  CHECK(vc.positionRow() == -1);
  CHECK(vc.noiseStd() == Eigen::Vector3d(0.05, 0.05, 0.01));
  CHECK(vc.unit() == "m/s, m/s, rad");
  CHECK(s::Gps(model, {{"attach", "chassis"}, {"channels", "position"}}).unit() == "m");
  CHECK(s::Gps(model, {{"attach", "chassis"}, {"channels", "velocity"}}).unit() == "m/s");
}

TEST_CASE("spatial sensors: readings synthesized by the protocol honour rates, outages, "
          "the course threshold and the pulse count") {
  const FreeBody model;
  // The body drives east with speed t (m/s) along a straight line, the rear-left wheel turning.
  const double dt = 0.01;
  const int steps = 300;
  mbobs::GroundTruth ground;
  ground.dt = dt;
  auto& truth = ground.truth;
  truth.q.resize(steps + 1, FreeBody::kSize);
  truth.qp.resize(steps + 1, FreeBody::kSize);
  truth.qpp.resize(steps + 1, FreeBody::kSize);
  for (int i = 0; i <= steps; ++i) {
    const double t = i * dt;
    const Eigen::Vector4d wheels(0, 0, t * t / 2 / 0.3, 0), rates(0, 0, t / 0.3, 0),
        accs(0, 0, 1 / 0.3, 0);
    const State st = rigidState(Eigen::Vector3d(t * t / 2, 5.0, 0.5), Eigen::Matrix3d::Identity(),
                                Eigen::Vector3d(t, 0, 0), Eigen::Vector3d::Zero(),
                                Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero(), wheels, rates,
                                accs);
    truth.t.push_back(t);
    truth.q.row(i) = st.q.transpose();
    truth.qp.row(i) = st.qp.transpose();
    truth.qpp.row(i) = st.qpp.transpose();
  }
  ground.uncorrected = truth;

  mbobs::SensorSet sensors;
  sensors.add(std::make_unique<s::Gps>(
      model, json{{"attach", "chassis"},
                  {"sigma_position_m", 0.0},
                  {"sigma_velocity_m_s", 0.0},
                  {"sigma_course_rad", 0.0},
                  {"outages_s", {{0.5, 1.0}}}}));
  sensors.add(std::make_unique<s::WheelEncoder>(
      model, json{{"attach", "wheel_angle_rl"}, {"sigma", 0.0}, {"period_s", 0.0}}));
  sensors.add(std::make_unique<s::Imu>(model, json{{"attach", "chassis"}}));
  REQUIRE(sensors.dimension() == 5 + 1 + 6);
  const auto readings = mbobs::synthesizeMeasurements(sensors, ground, 42);
  REQUIRE(readings.size() == static_cast<std::size_t>(steps));

  const double quantum = 2 * pi / 48;
  int gpsReadings = 0, courseReadings = 0, imuReadings = 0;
  for (int i = 1; i <= steps; ++i) {
    const double t = i * dt;
    const auto& m = readings[static_cast<std::size_t>(i - 1)];
    INFO("t = " << t);
    // GPS: 50 Hz (every second step), none in [0.5, 1.0), course from 2 m/s on.
    const bool onGrid = i % 2 == 0;
    const bool inOutage = t > 0.5 - 1e-9 && t < 1.0 - 1e-9;
    CHECK(bool(m.available[0]) == (onGrid && !inOutage));
    CHECK(m.available.segment(0, 4).all() == m.available[0]);
    if (m.available[0]) {
      ++gpsReadings;
      CHECK(m.values[0] == Approx(t * t / 2).margin(1e-12));
      CHECK(m.values[1] == Approx(5.0));
      CHECK(m.values[2] == Approx(t).margin(1e-12));
      CHECK(bool(m.available[4]) == (t >= 2.0 - 1e-9));
      if (m.available[4]) CHECK(m.values[4] == Approx(0.0).margin(1e-15));
    } else {
      CHECK_FALSE(m.available[4]);
    }
    courseReadings += m.available[4];
    // Wheel encoder: every step, whole pulses, at most one pulse below the angle.
    REQUIRE(m.available[5]);
    const double angle = t * t / 2 / 0.3;
    const double pulses = m.values[5] / quantum;
    CHECK(std::abs(pulses - std::round(pulses)) < 1e-9);
    CHECK(m.values[5] <= angle + 1e-12);
    CHECK(angle - m.values[5] < quantum);
    // IMU: 100 Hz = every step here; noisy, around (1, 0, 9.81) and zero rates.
    imuReadings += m.available[6];
    if (m.available[6]) {
      CHECK(std::abs(m.values[6] - 1.0) < 0.2);
      CHECK(std::abs(m.values[8] - 9.81) < 0.2);
      CHECK(std::abs(m.values[11]) < 0.01);
    }
  }
  CHECK(gpsReadings == 150 - 25);  // 150 on the grid, 25 of them (t = 0.5 .. 0.98) lost
  CHECK(courseReadings == 51);     // t = 2.00, 2.02, ..., 3.00
  CHECK(imuReadings == steps);
}

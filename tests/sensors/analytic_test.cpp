// Sensor readings against values known independently of the sensors' own formulas.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "accelerometer.hpp"
#include "accelerometer_3pt.hpp"
#include "angle.hpp"
#include "encoder.hpp"
#include "fourbar.hpp"
#include "gyroscope.hpp"
#include "mbobs/sensor_set.hpp"
#include "sensor_test_support.hpp"
#include "velocity.hpp"
#ifdef MBOBS_TEST_HAVE_FIVEBAR
#include "fivebar.hpp"
#endif

using namespace sensor_test;
using nlohmann::json;
namespace s = mbobs::sensors;

namespace {
constexpr double pi = std::numbers::pi;
constexpr double g = 9.81;

Eigen::VectorXd one(double x) { return Eigen::VectorXd::Constant(1, x); }

json acc(const std::string& body, double c1, double c2, double beta) {
  return {{"attach", body}, {"position_m", {c1, c2}}, {"axis_angle_rad", beta}};
}
}  // namespace

TEST_CASE("gyroscope on the four-bar crank reads the crank rate, encoder and velocity read θ, θ̇") {
  const mbobs::models::FourBar model;
  std::mt19937 rng(3);
  const auto gyro = make<s::Gyroscope>(model, {{"attach", "crank"}});
  const auto encoderByBody = make<s::Encoder>(model, {{"attach", "crank"}});
  const auto encoderByName = make<s::Encoder>(model, {{"attach", "theta"}});
  const auto velocity = make<s::Velocity>(model, {{"attach", "crank"}});
  for (int i = 0; i < 20; ++i) {
    const State st = randomState(model, rng);
    CHECK(measure(*gyro, st) == Approx(st.qp[4]).epsilon(1e-12).margin(1e-12));
    CHECK(measure(*encoderByBody, st) == st.q[4]);
    CHECK(measure(*encoderByName, st) == st.q[4]);
    CHECK(measure(*velocity, st) == st.qp[4]);
  }
  // Encoders are not wrapped: θ = 7 rad reads 7, and the crank's angle sensor reads 7 − 2π.
  const State st = stateAt(model, one(7.0), one(-1.5), one(0.3));
  CHECK(measure(*encoderByName, st) == 7.0);
  CHECK(measure(*velocity, st) == -1.5);
  CHECK(measure(*gyro, st) == Approx(-1.5).epsilon(1e-12));
  const auto angle = make<s::Angle>(model, {{"attach", "crank"}});
  CHECK(measure(*angle, st) == Approx(7.0 - 2.0 * pi).epsilon(1e-12));
}

#ifdef MBOBS_TEST_HAVE_FIVEBAR
TEST_CASE("gyroscopes on the five-bar cranks read the two crank rates") {
  const mbobs::models::FiveBar model;
  std::mt19937 rng(5);
  const auto gyro1 = make<s::Gyroscope>(model, {{"attach", "crank1"}});
  const auto gyro2 = make<s::Gyroscope>(model, {{"attach", "crank2"}});
  const auto enc1 = make<s::Encoder>(model, {{"attach", "theta1"}});
  const auto enc2 = make<s::Encoder>(model, {{"attach", "crank2"}});
  for (int i = 0; i < 20; ++i) {
    const State st = randomState(model, rng);
    CHECK(measure(*gyro1, st) == Approx(st.qp[6]).epsilon(1e-12).margin(1e-12));
    // crank2 is 3 → B, the opposite of θ2's B → 3: the same rate.
    CHECK(measure(*gyro2, st) == Approx(st.qp[7]).epsilon(1e-12).margin(1e-12));
    CHECK(measure(*enc1, st) == st.q[6]);
    CHECK(measure(*enc2, st) == st.q[7]);
  }
}
#endif

TEST_CASE("gyroscope equals the time derivative of the angle sensor along the motion") {
  std::mt19937 rng(11);
  for (const auto& model : models()) {
    SECTION(model->name()) {
      const auto& independent = model->independentIndices();
      const int f = model->dofCount();
      for (int i = 0; i < 10; ++i) {
        const State st = randomState(*model, rng);
        Eigen::VectorXd z(f), zp(f);
        for (int k = 0; k < f; ++k) {
          z[k] = st.q[independent[static_cast<std::size_t>(k)]];
          zp[k] = st.qp[independent[static_cast<std::size_t>(k)]];
        }
        // Positions at z ± δ·ż on the constraint manifold, from the current q (same branch).
        const double dt = 1e-5;
        const Eigen::VectorXd zero = Eigen::VectorXd::Zero(f);
        const State ahead = stateAt(*model, z + dt * zp, zero, zero, st.q);
        const State behind = stateAt(*model, z - dt * zp, zero, zero, st.q);
        for (const auto& body : model->planarBodies()) {
          INFO(model->name() << " body " << body.name);
          const auto gyro = make<s::Gyroscope>(*model, {{"attach", body.name}});
          const auto angle = make<s::Angle>(*model, {{"attach", body.name}});
          const double rate =
              std::remainder(measure(*angle, ahead) - measure(*angle, behind), 2.0 * pi) /
              (2.0 * dt);
          CHECK(measure(*gyro, st) == Approx(rate).epsilon(1e-6).margin(1e-6));
          // And through the chain rule: dh_angle/dt = h_q·q̇.
          const auto j = analytic(*angle, st);
          CHECK(measure(*gyro, st) == Approx(j.hq.dot(st.qp)).epsilon(1e-12).margin(1e-12));
        }
      }
    }
  }
}

TEST_CASE("angle sensor: absolute direction of first → second point, wrapped to the half-open interval from −π (excluded) to π") {
  const mbobs::models::FourBar model;
  const auto crank = make<s::Angle>(model, {{"attach", "crank"}});
  const auto rocker = make<s::Angle>(model, {{"attach", "rocker"}});
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(5);
  Eigen::VectorXd q(5);
  // p1 = (−2, −0): atan2 gives −π, the sensor reports +π.
  q << -2.0, -0.0, 5.0, 4.0, 0.0;
  CHECK(measure(*crank, {q, zero, zero}) == pi);
  q << -2.0, 0.0, 5.0, 4.0, 0.0;
  CHECK(measure(*crank, {q, zero, zero}) == pi);
  q << -2.0, -1e-9, 5.0, 4.0, 0.0;
  CHECK(measure(*crank, {q, zero, zero}) == Approx(-pi + 0.5e-9).epsilon(1e-15));
  // Rocker is 2 → B, B = (10, 0): from (5, 4) the direction is atan2(−4, 5).
  CHECK(measure(*rocker, {q, zero, zero}) == Approx(std::atan2(-4.0, 5.0)).epsilon(1e-15));
  // The crank at the four-bar's initial position θ = π/3 (the toolbox's mbeMechModelFourBars1).
  const State st = stateAt(model, one(pi / 3), one(0.0), one(0.0));
  CHECK(measure(*crank, st) == Approx(pi / 3).epsilon(1e-12));
}

TEST_CASE("accelerometer at rest measures −g projected on its axis") {
  // Four-bar at θ = π/3, q̇ = 0, q̈ = 0 (z̈ = 0): every point is at rest, so h = −g_s·e with
  // e = cos β·u1 + sin β·u2, u1 = (cos θ, sin θ) along the crank A → 1, u2 = (−sin θ, cos θ).
  // With g_s = (0, −9.81): along the bar (β = 0) h = 9.81·sin θ = 8.4957...; perpendicular
  // (β = π/2) h = 9.81·cos θ = 4.905.
  const mbobs::models::FourBar model;
  const double th = pi / 3;
  const State st = stateAt(model, one(th), one(0.0), one(0.0));
  REQUIRE(st.qpp.norm() < 1e-12);
  CHECK(measure(*make<s::Accelerometer>(model, acc("crank", 2, 0, 0)), st) ==
        Approx(g * std::sin(th)).epsilon(1e-12));
  CHECK(measure(*make<s::Accelerometer>(model, acc("crank", 2, 0, 0)), st) ==
        Approx(8.495709211).epsilon(1e-9));
  CHECK(measure(*make<s::Accelerometer>(model, acc("crank", 2, 0, pi / 2)), st) ==
        Approx(4.905).epsilon(1e-12));
  // Anywhere on the body, any axis: −g_s·e does not depend on the position.
  for (const double beta : {-pi / 4, 0.3, 2.0})
    CHECK(measure(*make<s::Accelerometer>(model, acc("crank", 1.1, -0.6, beta)), st) ==
          Approx(g * std::sin(th + beta)).epsilon(1e-12));
  // The sensor's own gravity, g_s = (1, −5): h = −(1·cos θ − 5·sin θ) along the bar.
  CHECK(measure(*make<s::Accelerometer>(
            model, {{"attach", "crank"}, {"gravity_m_s2", {1.0, -5.0}}}), st) ==
        Approx(5.0 * std::sin(th) - std::cos(th)).epsilon(1e-12));
  // Coupler (1 → 2) at rest: its direction is that of q[2..3] − q[0..1].
  const Eigen::Vector2d d(st.q[2] - st.q[0], st.q[3] - st.q[1]);
  const double phi = std::atan2(d.y(), d.x());
  CHECK(measure(*make<s::Accelerometer>(model, acc("coupler", 3, 1, 0.5)), st) ==
        Approx(g * std::sin(phi + 0.5)).epsilon(1e-12));
}

TEST_CASE("accelerometer on the crank: tangential L·θ̈, centripetal −L·θ̇², plus −g_s·e") {
  // On the crank (A fixed, A → 1) a point at distance c1 along the bar moves on a circle: its
  // acceleration is c1·θ̈·u2 − c1·θ̇²·u1. So with g_s = (0, −9.81):
  //   β = π/2: h = c1·θ̈ + 9.81·cos θ,   β = 0: h = −c1·θ̇² + 9.81·sin θ.
  const mbobs::models::FourBar model;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    const double th = pi * u(rng), thp = 3.0 * u(rng), thpp = 10.0 * u(rng);
    const State st = stateAt(model, one(th), one(thp), one(thpp));
    for (const double c1 : {2.0, 3.0, 4.0, 0.0}) {
      INFO("θ = " << th << ", θ̇ = " << thp << ", θ̈ = " << thpp << ", c1 = " << c1);
      CHECK(measure(*make<s::Accelerometer>(model, acc("crank", c1, 0, pi / 2)), st) ==
            Approx(c1 * thpp + g * std::cos(th)).epsilon(1e-10).margin(1e-10));
      CHECK(measure(*make<s::Accelerometer>(model, acc("crank", c1, 0, 0)), st) ==
            Approx(-c1 * thp * thp + g * std::sin(th)).epsilon(1e-10).margin(1e-10));
    }
    // The toolbox demo's accelerometer set: at point 1 with the frame from point 1 towards A. On
    // the crank that is position [L, 0] with axis −u1 (β = π): h = +L·θ̇² − 9.81·sin θ.
    CHECK(measure(*make<s::Accelerometer>(model, acc("crank", 2, 0, pi)), st) ==
          Approx(2.0 * thp * thp - g * std::sin(th)).epsilon(1e-10).margin(1e-10));
  }
}

TEST_CASE("accelerometer at a body's second point reads that point's acceleration") {
  // Rigid-body consistency: on the coupler, position [|d|, 0] is point 2, whose acceleration
  // is q̈[2..3]; on the rocker (2 → B) it is the fixed point B (zero acceleration). Holds only
  // if the α·ρn̂ − ω²·ρr̂ terms are right.
  std::mt19937 rng(23);
  for (const auto& model : models()) {
    SECTION(model->name()) {
      for (int i = 0; i < 10; ++i) {
        const State st = randomState(*model, rng);
        for (const auto& body : model->planarBodies()) {
          const Eigen::Vector2d p1 = s::pointPosition(body.first, st.q);
          const Eigen::Vector2d p2 = s::pointPosition(body.second, st.q);
          const Eigen::Vector2d a2 = s::pointRate(body.second, st.qpp);
          const Eigen::Vector2d d = p2 - p1;
          const double heading = std::atan2(d.y(), d.x());
          for (const double beta : {0.0, pi / 2, -1.1}) {
            INFO(model->name() << " body " << body.name << " β = " << beta);
            const Eigen::Vector2d e(std::cos(heading + beta), std::sin(heading + beta));
            const double expected = (a2 - Eigen::Vector2d(0.0, -g)).dot(e);
            CHECK(measure(*make<s::Accelerometer>(*model, acc(body.name, d.norm(), 0, beta)), st) ==
                  Approx(expected).epsilon(1e-9).margin(1e-9));
          }
        }
      }
    }
  }
}

TEST_CASE("sensors: names, units, defaults and the SensorSet stacking") {
  const mbobs::models::FourBar model;
  const auto gyro = make<s::Gyroscope>(model, {{"attach", "coupler"}});
  const auto accel = make<s::Accelerometer>(model, {{"attach", "crank"}, {"period_s", 0.02}});
  const auto enc = make<s::Encoder>(model, {{"attach", "theta"}, {"sigma", 0.5}});
  const auto vel = make<s::Velocity>(model, {{"attach", "crank"}});
  const auto ang = make<s::Angle>(model, {{"attach", "rocker"}});
  CHECK(gyro->name() == "gyroscope:coupler");
  CHECK(accel->name() == "accelerometer:crank");
  CHECK(enc->name() == "encoder:theta");
  CHECK(vel->name() == "velocity:crank");
  CHECK(ang->name() == "angle:rocker");
  CHECK(gyro->unit() == "rad/s");
  CHECK(accel->unit() == "m/s^2");
  CHECK(enc->unit() == "rad");
  CHECK(vel->unit() == "rad/s");
  CHECK(ang->unit() == "rad");
  CHECK_FALSE(gyro->dependsOnAcceleration());
  CHECK(accel->dependsOnAcceleration());
  CHECK_FALSE(enc->dependsOnAcceleration());
  CHECK_FALSE(vel->dependsOnAcceleration());
  CHECK_FALSE(ang->dependsOnAcceleration());
  for (const auto* sensor : {gyro.get(), accel.get(), enc.get(), vel.get(), ang.get()})
    CHECK(sensor->dimension() == 1);
  const double deg1 = pi / 180.0;
  CHECK(gyro->noiseStd()[0] == 9.839439e-4);
  CHECK(accel->noiseStd()[0] == 5.637583e-2);
  CHECK(enc->noiseStd()[0] == 0.5);
  CHECK(vel->noiseStd()[0] == Approx(deg1).epsilon(1e-15));
  CHECK(ang->noiseStd()[0] == Approx(deg1).epsilon(1e-15));
  CHECK(make<s::Encoder>(model, {{"attach", "theta"}})->noiseStd()[0] ==
        Approx(0.0174532925199).epsilon(1e-11));
  CHECK(gyro->samplePeriod() == 0.0);
  CHECK(accel->samplePeriod() == 0.02);
  CHECK(make<s::Gyroscope>(model, {{"attach", "crank"}, {"sigma", 0}})->noiseStd()[0] == 0.0);

  // In a SensorSet the Jacobians are written into strided row blocks of larger matrices.
  std::mt19937 rng(29);
  const State st = randomState(model, rng);
  mbobs::SensorSet set;
  set.add(make<s::Gyroscope>(model, {{"attach", "coupler"}}));
  set.add(make<s::Accelerometer>(model, acc("crank", 2, 0, pi / 2)));
  set.add(make<s::Encoder>(model, {{"attach", "theta"}}));
  set.add(make<s::Velocity>(model, {{"attach", "theta"}}));
  set.add(make<s::Angle>(model, {{"attach", "coupler"}}));
  REQUIRE(set.dimension() == 5);
  CHECK(set.dependsOnAcceleration());
  Eigen::VectorXd y(5);
  Eigen::MatrixXd hq = Eigen::MatrixXd::Constant(5, 5, 9.0), hqp = hq, hqpp = hq;
  set.measure(st.q, st.qp, st.qpp, y);
  set.jacobians(st.q, st.qp, st.qpp, hq, hqp, hqpp);
  for (std::size_t i = 0; i < set.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    CHECK(y[row] == measure(set[i], st));
    const auto j = analytic(set[i], st);
    CHECK(hq.row(row) == j.hq);
    CHECK(hqp.row(row) == j.hqp);
    CHECK(hqpp.row(row) == j.hqpp);
  }

  // With a mask of available channels only the sensors with a reading are evaluated; the other
  // rows are left as they were.
  Eigen::Array<bool, Eigen::Dynamic, 1> available = Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(5, false);
  available[1] = available[3] = true;
  Eigen::VectorXd masked = Eigen::VectorXd::Constant(5, 7.0);
  Eigen::MatrixXd mq = Eigen::MatrixXd::Constant(5, 5, 7.0), mqp = mq, mqpp = mq;
  set.measure(st.q, st.qp, st.qpp, masked, available);
  set.jacobians(st.q, st.qp, st.qpp, mq, mqp, mqpp, available);
  for (Eigen::Index row = 0; row < 5; ++row) {
    if (available[row]) {
      CHECK(masked[row] == y[row]);
      CHECK(mq.row(row) == hq.row(row));
      CHECK(mqp.row(row) == hqp.row(row));
      CHECK(mqpp.row(row) == hqpp.row(row));
    } else {
      CHECK(masked[row] == 7.0);
      CHECK((mq.row(row).array() == 7.0).all());
      CHECK((mqp.row(row).array() == 7.0).all());
      CHECK((mqpp.row(row).array() == 7.0).all());
    }
  }
}

TEST_CASE("sensors: coincident points are a NumericalError naming the sensor") {
  const mbobs::models::FourBar model;
  Eigen::VectorXd q(5), zero = Eigen::VectorXd::Zero(5);
  q << 0.0, 0.0, 8.0, 0.0, 0.0;  // point 1 on A: the crank has L² = 0
  Eigen::VectorXd y(1);
  Eigen::MatrixXd hq(1, 5), hqp(1, 5), hqpp(1, 5);
  for (const auto& sensor : {make<s::Gyroscope>(model, {{"attach", "crank"}}),
                             make<s::Accelerometer>(model, {{"attach", "crank"}}),
                             make<s::Angle>(model, {{"attach", "crank"}})}) {
    INFO(sensor->name());
    CHECK_THROWS_AS(sensor->measure(q, zero, zero, y), mbobs::NumericalError);
    CHECK_THROWS_WITH(sensor->jacobians(q, zero, zero, hq, hqp, hqpp),
                      Catch::Contains(sensor->name()));
  }
  // The coupler (1 → 2) is fine at that q.
  CHECK_NOTHROW(make<s::Gyroscope>(model, {{"attach", "coupler"}})->measure(q, zero, zero, y));
  // Wrong argument sizes are caller bugs, reported as mbobs::Error.
  Eigen::VectorXd shortQ(4);
  shortQ.setZero();
  CHECK_THROWS_AS(make<s::Encoder>(model, {{"attach", "theta"}})->measure(shortQ, zero, zero, y),
                  mbobs::Error);
  Eigen::MatrixXd wide(1, 6);
  CHECK_THROWS_AS(
      make<s::Velocity>(model, {{"attach", "theta"}})->jacobians(q, zero, zero, wide, hqp, hqpp),
      mbobs::Error);
}

TEST_CASE("accelerometer_3pt: a point's acceleration along a body's direction, no gravity") {
  // On the four-bar the crank's second point 1 moves on a circle of radius L = 2 about A:
  // along the crank (u1 = (cos θ, sin θ)) it reads the centripetal −L·θ̇² and nothing of θ̈ or g.
  const mbobs::models::FourBar model;
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto alongCrank = make<s::Accelerometer3pt>(model, {{"attach", "crank"}});
  for (int i = 0; i < 20; ++i) {
    const double th = pi * u(rng), thp = 3.0 * u(rng), thpp = 10.0 * u(rng);
    const State st = stateAt(model, one(th), one(thp), one(thpp));
    INFO("θ = " << th << ", θ̇ = " << thp << ", θ̈ = " << thpp);
    CHECK(measure(*alongCrank, st) == Approx(-2.0 * thp * thp).epsilon(1e-10).margin(1e-10));
  }
  // Any pair of bodies: p̈3 · (p2 − p1)/|p2 − p1| with the points read off the state directly.
  for (const auto& m : models()) {
    for (int i = 0; i < 5; ++i) {
      const State st = randomState(*m, rng);
      for (const auto& direction : m->planarBodies())
        for (const auto& measured : m->planarBodies()) {
          if (measured.second.fixed) continue;
          const Eigen::Vector2d d = s::pointPosition(direction.second, st.q) - s::pointPosition(direction.first, st.q);
          const double expected = s::pointRate(measured.second, st.qpp).dot(d.normalized());
          INFO(m->name() << ": along " << direction.name << ", point 2 of " << measured.name);
          CHECK(measure(*make<s::Accelerometer3pt>(*m, {{"attach", direction.name}, {"point_body", measured.name}}), st) ==
                Approx(expected).epsilon(1e-12).margin(1e-12));
        }
    }
  }
}

// Every sensor's analytic Jacobians against central finite differences at random consistent
// states of the linkages, for every body and a range of accelerometer positions and axes.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <sstream>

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
namespace s = mbobs::sensors;

namespace {

constexpr int kStates = 25;

void requireMatch(const Eigen::RowVectorXd& a, const Eigen::RowVectorXd& fd, const char* what) {
  for (Eigen::Index k = 0; k < a.size(); ++k) {
    INFO(what << "[" << k << "]: analytic " << a[k] << ", finite differences " << fd[k]);
    CHECK(std::abs(a[k] - fd[k]) <= 1e-6 * std::max(1.0, std::abs(fd[k])));
  }
}

void checkAgainstFiniteDifferences(const mbobs::Sensor& sensor, const State& state,
                                   bool angular = false) {
  INFO("sensor " << sensor.name() << "\nq = " << state.q.transpose() << "\nqp = "
                 << state.qp.transpose() << "\nqpp = " << state.qpp.transpose());
  const auto a = analytic(sensor, state);
  const auto fd = finiteDifferences(sensor, state, angular);
  requireMatch(a.hq, fd.hq, "dh/dq");
  requireMatch(a.hqp, fd.hqp, "dh/dqp");
  requireMatch(a.hqpp, fd.hqpp, "dh/dqpp");
  if (!sensor.dependsOnAcceleration()) CHECK(a.hqpp.isZero(0.0));
}

// Positions [c1, c2] (m) and axes β (rad): those of the sensor sets of the toolbox's demo plus
// off-axis ones.
const double kPositions[][2] = {{0, 0}, {2, 0}, {3, 0}, {4, 0}, {1.3, -0.7}, {0, 0.5}, {-0.4, 2.2}};
constexpr double kPi = std::numbers::pi;  // not `pi`: analytic_test.cpp, same unity batch, has one
const double kAxes[] = {0.0, kPi / 2, -kPi / 4, kPi / 2 + kPi / 10, -kPi / 2 - kPi / 10, kPi, 2.3};

}  // namespace

TEST_CASE("sensors: analytic Jacobians match central finite differences") {
  std::mt19937 rng(20240611);
  for (const auto& model : models()) {
    SECTION(model->name()) {
      const auto bodies = model->planarBodies();
      REQUIRE(!bodies.empty());
      std::vector<std::unique_ptr<mbobs::Sensor>> sensors, angles;
      for (const auto& body : bodies) {
        sensors.push_back(make<s::Gyroscope>(*model, {{"attach", body.name}}));
        angles.push_back(make<s::Angle>(*model, {{"attach", body.name}}));
        for (const auto& c : kPositions)
          for (const double beta : kAxes)
            sensors.push_back(make<s::Accelerometer>(
                *model, {{"attach", body.name}, {"position_m", {c[0], c[1]}},
                         {"axis_angle_rad", beta}}));
        // Another gravity vector of the sensor's own.
        sensors.push_back(make<s::Accelerometer>(
            *model, {{"attach", body.name}, {"position_m", {1.0, 0.25}},
                     {"axis_angle_rad", 0.4}, {"gravity_m_s2", {3.0, -7.0}}}));
      }
      for (const auto& direction : bodies)
        for (const auto& measured : bodies)
          for (const char* point : {"first", "second"})
            if (!(std::string(point) == "first" ? measured.first : measured.second).fixed)
              sensors.push_back(make<s::Accelerometer3pt>(
                  *model, {{"attach", direction.name}, {"point_body", measured.name}, {"point", point}}));
      for (const auto& name : model->coordinateNames()) {
        sensors.push_back(make<s::Encoder>(*model, {{"attach", name}}));
        sensors.push_back(make<s::Velocity>(*model, {{"attach", name}}));
      }
      for (int i = 0; i < kStates; ++i) {
        const State state = randomState(*model, rng);
        for (const auto& sensor : sensors) checkAgainstFiniteDifferences(*sensor, state);
        for (const auto& sensor : angles) checkAgainstFiniteDifferences(*sensor, state, true);
      }
    }
  }
}

TEST_CASE("sensors: Jacobians off the constraint manifold and far from the origin") {
  // The Jacobians are partial derivatives of the formulas, valid at any (q, q̇, q̈): also at
  // states that violate the constraints (as a filter's predicted state does).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (const auto& model : models()) {
    SECTION(model->name()) {
      std::vector<std::unique_ptr<mbobs::Sensor>> sensors;
      for (const auto& body : model->planarBodies()) {
        sensors.push_back(make<s::Gyroscope>(*model, {{"attach", body.name}}));
        sensors.push_back(make<s::Accelerometer>(
            *model, {{"attach", body.name}, {"position_m", {2.0, -1.0}},
                     {"axis_angle_rad", 1.0}}));
      }
      const auto n = model->coordinateCount();
      for (int i = 0; i < 20; ++i) {
        State state{Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
        for (Eigen::Index k = 0; k < n; ++k) {
          state.q[k] = u(rng);
          state.qp[k] = u(rng);
          state.qpp[k] = 4.0 * u(rng);
        }
        for (const auto& sensor : sensors) checkAgainstFiniteDifferences(*sensor, state);
      }
    }
  }
}

TEST_CASE("sensors: measureWithJacobians gives exactly what measure and jacobians give") {
  std::mt19937 rng(20261222);
  for (const auto& model : models()) {
    SECTION(model->name()) {
      std::vector<std::unique_ptr<mbobs::Sensor>> sensors;
      for (const auto& body : model->planarBodies()) {
        sensors.push_back(make<s::Gyroscope>(*model, {{"attach", body.name}}));  // its own override
        sensors.push_back(make<s::Angle>(*model, {{"attach", body.name}}));
        sensors.push_back(make<s::Accelerometer>(*model, {{"attach", body.name}, {"position_m", {1.3, -0.7}}}));
      }
      for (const auto& name : model->coordinateNames()) sensors.push_back(make<s::Encoder>(*model, {{"attach", name}}));
      const int n = model->coordinateCount();
      for (int i = 0; i < 5; ++i) {
        const State state = randomState(*model, rng);
        for (const auto& sensor : sensors) {
          INFO("sensor " << sensor->name());
          const int rows = sensor->dimension();
          Eigen::VectorXd y(rows), yFused(rows);
          // Filled with garbage first: every entry must be written.
          Eigen::MatrixXd hq = Eigen::MatrixXd::Constant(rows, n, 7.0), hqp = hq, hqpp = hq;
          Eigen::MatrixXd fq = Eigen::MatrixXd::Constant(rows, n, -3.0), fqp = fq, fqpp = fq;
          sensor->measure(state.q, state.qp, state.qpp, y);
          sensor->jacobians(state.q, state.qp, state.qpp, hq, hqp, hqpp);
          sensor->measureWithJacobians(state.q, state.qp, state.qpp, yFused, fq, fqp, fqpp);
          CHECK(yFused == y);
          CHECK(fq == hq);
          CHECK(fqp == hqp);
          CHECK(fqpp == hqpp);
        }
      }
    }
  }
}

TEST_CASE("accelerometer_3pt: the toolbox's Jacobian rule differs from the derivative") {
  // mbeSensorAccelerometer3pt takes ∂u1/∂p2 as I/L²: on the four-bar coupler (L = 8 m) its
  // ∂h/∂q is off wherever p̈3 has a component along u1 or L ≠ 1, and its q̈ part is exact.
  std::mt19937 rng(11);
  const mbobs::models::FourBar model;
  const nlohmann::json exact = {{"attach", "coupler"}, {"point_body", "coupler"}, {"point", "second"}};
  nlohmann::json reference = exact;
  reference["jacobian"] = "reference";
  const s::Accelerometer3pt e(model, exact), r(model, reference);
  CHECK(r.referenceJacobian());
  CHECK_FALSE(e.referenceJacobian());
  for (int i = 0; i < 5; ++i) {
    const State state = randomState(model, rng);
    const auto a = analytic(r, state);
    const auto fd = finiteDifferences(r, state, false);
    CHECK((a.hq - fd.hq).cwiseAbs().maxCoeff() > 1e-3 * std::max(1.0, fd.hq.cwiseAbs().maxCoeff()));
    requireMatch(a.hqpp, fd.hqpp, "dh/dqpp");
    CHECK(measure(r, state) == measure(e, state));
  }
}

// The accelerometer on the vehicle: its reading from the integrator's q̈ against finite
// differences of the truth's velocities, and the first-order dynamic sensitivity ∂z̈/∂(z, ż)
// that errorEKF's "acceleration_jacobian": "dynamic" uses, against finite differences of the
// matrix-R accelerations; its sparse path (M, K, C on the model's patterns) against the dense one.
#include <cmath>

#include <catch2/catch.hpp>

#include "acceleration_sensitivity.hpp"
#include "matrix_r_differences.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/estimation.hpp"
#include "mbobs/index_ops.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/registry.hpp"
#include "mbobs/runner/experiment.hpp"
#include "mbobs/runner/instantiate.hpp"
#include "mbobs/sensor_set.hpp"

namespace {
using mbobs::runner::StudyFactory;

mbobs::runner::Experiment carPark(double duration) {
  auto e = mbobs::runner::readExperimentFile(std::string(MBOBS_TEST_SOURCE_DIR) + "/configs/vehicle-parking-lot.json");
  e.duration = duration;
  return e;
}
}  // namespace

TEST_CASE("vehicle observer: the accelerometer reads the finite-difference acceleration of the truth",
          "[vehicle][observer][imu]") {
  const auto e = carPark(3.0);
  StudyFactory factory(e, false);
  const auto truth = factory.truthModel();
  const auto g = mbobs::simulateGroundTruth(*truth, *truth, e.duration, e.dt, e.truthFormulation);
  // An IMU away from the centre of mass, so the centripetal and Euler terms count.
  mbobs::SensorSet imu;
  imu.add(mbobs::PluginRegistry::instance().createSensor(
      "imu", *truth, {{"attach", "chassis"}, {"position_m", {0.8, 0.3, 0.4}}}));
  const int p = imu.dimension();
  Eigen::VectorXd stored(p), differenced(p);
  double worst = 0.0, sum = 0.0;
  long count = 0;
  for (Eigen::Index i = 10; i + 1 < static_cast<Eigen::Index>(g.truth.size()); ++i) {
    const Eigen::VectorXd q = g.truth.q.row(i).transpose(), qp = g.truth.qp.row(i).transpose();
    imu.measure(q, qp, g.truth.qpp.row(i).transpose(), stored);
    const Eigen::VectorXd qpp = (g.truth.qp.row(i + 1) - g.truth.qp.row(i - 1)).transpose() / (2.0 * e.dt);
    imu.measure(q, qp, qpp, differenced);
    const double d = (stored.head(3) - differenced.head(3)).cwiseAbs().maxCoeff();
    worst = std::max(worst, d);
    sum += d * d;
    ++count;
    // Specific force: at rest-like driving the vertical channel carries +g.
    CHECK(stored[2] > 8.0);
    CHECK(stored[2] < 11.5);
  }
  const double rms = std::sqrt(sum / static_cast<double>(count));
  INFO("accelerometer from q̈ against central differences of q̇: rms " << rms << ", worst " << worst << " m/s²");
  // The device's own noise is 0.02 m/s²: the integrator's q̈ is well below it.
  CHECK(rms < 0.02);
  CHECK(worst < 0.1);
}

TEST_CASE("vehicle observer: the dynamic acceleration sensitivity matches finite differences of matrix R",
          "[vehicle][observer][imu]") {
  const auto e = carPark(1.0);
  StudyFactory factory(e, false);
  const auto model = factory.filterModel(0);
  // A driving, loaded state: 1 s into the car-park drive.
  const auto state = mbobs_test::drivingState(*model, e);
  const int f = model->dofCount();
  mbobs::Kinematics kinematics(*model);
  kinematics.setTime(state.t);
  kinematics.setConfiguration(state.q);
  mbobs::filters::AccelerationSensitivity sensitivity(*model, {});
  sensitivity.compute(state.q, state.qp, state.t, kinematics.R());
  const auto differences =
      mbobs_test::matrixRDifferences(*model, state, Eigen::VectorXd::Zero(model->coordinateCount()));
  const auto& byPosition = differences.byPosition;
  const auto& byVelocity = differences.byVelocity;
  const double position = (sensitivity.byPosition() - byPosition).norm() / byPosition.norm();
  const double velocity = (sensitivity.byVelocity() - byVelocity).norm() / byVelocity.norm();
  INFO("relative error (Frobenius) of the first-order sensitivity: position " << position << ", velocity "
                                                                              << velocity);
  // First order only (no ∂M/∂q, ∂R/∂q or constraint-force terms): measured 7e-4 and 1e-5.
  CHECK(position < 0.01);
  CHECK(velocity < 0.01);
  // The stiff entries, the tyre and suspension terms on the travels and wheel angles, closely.
  for (int j = 6; j < f; ++j) {
    INFO("DOF " << j);
    CHECK(std::abs(sensitivity.byPosition()(j, j) - byPosition(j, j)) < 0.02 * std::abs(byPosition(j, j)) + 1e-6);
  }
}

TEST_CASE("vehicle observer: the dynamic acceleration sensitivity is the same on the sparse and the dense path",
          "[vehicle][observer][imu]") {
  const auto e = carPark(1.0);
  StudyFactory factory(e, false);
  const auto model = factory.filterModel(0);
  REQUIRE(model->hasSparseStructure());
  // A driving, loaded state: 1 s into the car-park drive (tyres slipping, steering).
  const auto g = mbobs::simulateGroundTruth(*model, *model, e.duration, e.dt, e.truthFormulation);
  const Eigen::Index last = static_cast<Eigen::Index>(g.truth.size()) - 1;
  const Eigen::VectorXd q = g.truth.q.row(last).transpose(), qp = g.truth.qp.row(last).transpose();
  const double t = g.truth.t[static_cast<std::size_t>(last)];
  mbobs::Kinematics kinematics(*model);
  kinematics.setTime(t);
  kinematics.setConfiguration(q);
  using Path = mbobs::filters::AccelerationSensitivity::Path;
  const std::vector<int> kinematicOnly = {0, 1};  // x, y as the shipped observer
  mbobs::filters::AccelerationSensitivity sparse(*model, kinematicOnly), dense(*model, kinematicOnly, Path::dense);
  CHECK(sparse.sparse());
  CHECK_FALSE(dense.sparse());
  sparse.compute(q, qp, t, kinematics.R());
  dense.compute(q, qp, t, kinematics.R());
  const double position = (sparse.byPosition() - dense.byPosition()).norm() / dense.byPosition().norm();
  const double velocity = (sparse.byVelocity() - dense.byVelocity()).norm() / dense.byVelocity().norm();
  INFO("sparse against dense (relative, Frobenius): position " << position << ", velocity " << velocity);
  CHECK(dense.byPosition().norm() > 1.0);  // a loaded state: the tyre terms are there
  CHECK(position < 1e-12);
  CHECK(velocity < 1e-12);
  CHECK(sparse.byPosition().col(0).isZero(0.0));
}

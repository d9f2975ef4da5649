// Generalized forces of the vehicle: K = −∂Q/∂q and C = −∂Q/∂q̇ against central differences of
// forces() at random states with the tyres loaded and every input active (exact, including the
// tyres and the inertia forces), the sparse values (symmetric parts) against the dense matrices,
// and the conservative forces against the potential energy.
#include <catch2/catch.hpp>

#include "support.hpp"

namespace {

namespace L = mbobs::vehicle::layout;
using mbobs::vehicle::VehicleModel;

/// K and C of the model at state s (time t) against central differences of forces(); returns them.
std::pair<Eigen::MatrixXd, Eigen::MatrixXd> checkAgainstDifferences(const VehicleModel& model, const mbobs::State& s,
                                                                    double t) {
  const int n = L::n;
  Eigen::MatrixXd K(n, n), C(n, n);
  model.forceJacobians(s.q, s.qp, t, K, C);
  auto byPosition = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd Q(n);
    model.forces(x, s.qp, t, Q);
    return Q;
  };
  auto byVelocity = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd Q(n);
    model.forces(s.q, x, t, Q);
    return Q;
  };
  INFO("|K| = " << K.cwiseAbs().maxCoeff() << ", |C| = " << C.cwiseAbs().maxCoeff());
  CHECK(vt::relativeError(K, -vt::jacobianFD(byPosition, s.q, 1e-7)) < 1e-6);
  CHECK(vt::relativeError(C, -vt::jacobianFD(byVelocity, s.qp, 1e-6)) < 1e-6);
  return {K, C};
}

void checkForceJacobians(const VehicleModel& model, std::uint32_t seed) {
  std::mt19937 rng(seed);
  const int n = L::n;
  for (int trial = 0; trial < 6; ++trial) {
    const double t = 0.3 + 0.6 * trial;  // steering, drive torque and brake pressure all non-zero
    const auto s = vt::randomState(model, rng, t);
    for (int k = 0; k < 4; ++k) REQUIRE(model.cornerState(k, s.q, s.qp).load_N > 100.0);
    INFO("trial " << trial);
    const auto [K, C] = checkAgainstDifferences(model, s, t);
    CHECK((K - K.transpose()).cwiseAbs().maxCoeff() > 1.0);  // really not symmetric

    // Sparse values: K and C themselves, on a symmetric pattern that holds every non-zero.
    const auto pattern = model.forceJacobianPattern();
    Eigen::VectorXd kv(static_cast<Eigen::Index>(pattern.size())), cv(kv.size());
    model.forceJacobianValues(s.q, s.qp, t, kv, cv);
    Eigen::MatrixXd Ks = Eigen::MatrixXd::Zero(n, n), Cs = Eigen::MatrixXd::Zero(n, n);
    Eigen::MatrixXi covered = Eigen::MatrixXi::Zero(n, n);
    for (std::size_t e = 0; e < pattern.size(); ++e) {
      Ks(pattern.row[e], pattern.col[e]) = kv[static_cast<Eigen::Index>(e)];
      Cs(pattern.row[e], pattern.col[e]) = cv[static_cast<Eigen::Index>(e)];
      covered(pattern.row[e], pattern.col[e]) = 1;
    }
    CHECK((Ks - K).cwiseAbs().maxCoeff() < 1e-9 * (1.0 + K.cwiseAbs().maxCoeff()));
    CHECK((Cs - C).cwiseAbs().maxCoeff() < 1e-9 * (1.0 + C.cwiseAbs().maxCoeff()));
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c)
        if (K(r, c) != 0.0 || C(r, c) != 0.0) CHECK(covered(r, c) == 1);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) CHECK(covered(r, c) == covered(c, r));
  }
}

}  // namespace

TEST_CASE("vehicle: K and C match central differences of the forces (default tyre)", "[vehicle][derivatives]") {
  checkForceJacobians(vt::makeModel({{"maneuver", vt::testManeuver()}, {"ackermann", 0.5}}), 31);
}

TEST_CASE("vehicle: K and C match central differences of the forces (tyre with shifts, stiffer dampers)",
          "[vehicle][derivatives]") {
  checkForceJacobians(vt::makeModel({{"maneuver", vt::testManeuver()},
                                     {"tyre",
                                      {{"type", "magic_formula"},
                                       {"lambda_mu_x", 0.7},
                                       {"pHy1_rad", 0.003},
                                       {"pVy1", 0.02},
                                       {"rVy1", 0.05},
                                       {"rVy5", 1.9},
                                       {"rVy6", 10.0}}},
                                     {"tyre_radial_damping_N_s_m", 900.0},
                                     {"suspension_damping_N_s_m", {2000.0, 3000.0}}}),
                      32);
}

TEST_CASE("vehicle: K and C match central differences where the feed-forward's slip limit fades a torque",
          "[vehicle][derivatives][feedforward]") {
  // Feed-forward of +3 m/s² on every wheel (half the drive in front) with a slip limit of 0.02;
  // each wheel's spin set so that its slip is 0.03, in the middle of the fade band.
  const std::string log = vt::writeTemporary("feedforward-fade.csv", "time,ax,steer\n0,3,0.05\n10,3,0.05\n");
  const VehicleModel model = vt::makeModel(
      {{"drive_front_share", 0.5}, {"feedforward_slip_limit", 0.02},
       {"maneuver", {{"file", log}, {"time_column", "time"},
                     {"columns", {{"steering_rad", "steer"}, {"drive_torque_Nm", nullptr},
                                  {"brake_pressure_Pa", nullptr}, {"longitudinal_acceleration_m_s2", "ax"}}}}}});
  std::mt19937 rng(33);
  const int n = L::n;
  for (int trial = 0; trial < 4; ++trial) {
    const double t = 1.0 + trial;
    auto s = vt::randomState(model, rng, t);
    for (int k = 0; k < 4; ++k) {
      // κ is affine in the spin rate: two evaluations place it.
      const double w0 = s.qp[L::wheelAngle(k)];
      const double k0 = model.cornerState(k, s.q, s.qp).longitudinalSlip;
      s.qp[L::wheelAngle(k)] = w0 + 1.0;
      const double k1 = model.cornerState(k, s.q, s.qp).longitudinalSlip;
      s.qp[L::wheelAngle(k)] = w0 + (0.03 - k0) / (k1 - k0);
      const auto corner = model.cornerState(k, s.q, s.qp);
      REQUIRE(corner.load_N > 100.0);
      REQUIRE(corner.longitudinalSlip == Approx(0.03).epsilon(1e-3));
    }
    INFO("trial " << trial);
    checkAgainstDifferences(model, s, t);
    // The fade is really acting: the same state without the limit has other forces on the wheels.
    Eigen::VectorXd limited(n), full(n);
    model.forces(s.q, s.qp, t, limited);
    const VehicleModel unlimited = vt::makeModel(
        {{"drive_front_share", 0.5},
         {"maneuver", {{"file", log}, {"time_column", "time"},
                       {"columns", {{"steering_rad", "steer"}, {"drive_torque_Nm", nullptr},
                                    {"brake_pressure_Pa", nullptr}, {"longitudinal_acceleration_m_s2", "ax"}}}}}});
    unlimited.forces(s.q, s.qp, t, full);
    for (int k = 0; k < 4; ++k) CHECK(full[L::wheelAngle(k)] - limited[L::wheelAngle(k)] > 10.0);
  }
}

TEST_CASE("vehicle: at rest the forces are minus the gradient of the potential energy", "[vehicle]") {
  const VehicleModel model =
      vt::makeModel({{"suspension_preload_N", {1500.0, 1800.0}}, {"tyre", {{"type", "frictionless"}}}});
  std::mt19937 rng(41);
  const int n = L::n;
  for (int trial = 0; trial < 5; ++trial) {
    const auto s = vt::randomState(model, rng, 0.0);
    const Eigen::VectorXd rest = Eigen::VectorXd::Zero(n);
    Eigen::VectorXd Q(n);
    model.forces(s.q, rest, 0.0, Q);
    auto V = [&](const Eigen::VectorXd& x) {
      Eigen::VectorXd out(1);
      out[0] = model.potentialEnergy(x);
      return out;
    };
    const Eigen::VectorXd gradient = vt::jacobianFD(V, s.q, 1e-6).transpose();
    CHECK(vt::relativeError(Q, -gradient) < 1e-7);
  }
}

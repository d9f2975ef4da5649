// Constraints of the vehicle: every derivative against central differences at random states,
// the sparse values against the dense matrices, the steering driving constraint Φ(q) = b(t) after
// the position problem, and the knuckle's spin identity ω·a = ẇ·(a × w).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "mbobs/kinematic_derivatives.hpp"
#include "mbobs/kinematics.hpp"
#include "support.hpp"

namespace {

namespace L = mbobs::vehicle::layout;
using mbobs::vehicle::VehicleModel;

VehicleModel steeredModel(double ackermann) {
  return vt::makeModel({{"maneuver", vt::testManeuver()}, {"ackermann", ackermann}});
}

Eigen::MatrixXd dense(const mbobs::SparsityPattern& p, const Eigen::VectorXd& values) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(p.rows, p.cols);
  for (std::size_t k = 0; k < p.size(); ++k) out(p.row[k], p.col[k]) += values[static_cast<Eigen::Index>(k)];
  return out;
}

}  // namespace

TEST_CASE("vehicle: sizes, names and independent coordinates", "[vehicle]") {
  const VehicleModel model = vt::makeModel();
  CHECK(model.coordinateCount() == 47);
  CHECK(model.constraintCount() == 33);
  CHECK(model.dofCount() == 14);
  const auto names = model.coordinateNames();
  REQUIRE(names.size() == 47);
  CHECK(names[0] == "x");
  CHECK(names[3] == "yaw");
  CHECK(names[5] == "roll");
  CHECK(names[6] == "u_x");
  CHECK(names[14] == "w_z");
  CHECK(names[15] == "c_fl_x");
  CHECK(names[26] == "c_rr_z");
  CHECK(names[27] == "a_fl_x");
  CHECK(names[39] == "suspension_fl");
  CHECK(names[46] == "wheel_angle_rr");
  CHECK(model.coordinateIndex("suspension_rl") == L::travel(2));
  CHECK(model.coordinateIndex("wheel_angle_fr") == L::wheelAngle(1));
  const std::vector<int> independent = {0, 1, 2, 3, 4, 5, 39, 40, 41, 42, 43, 44, 45, 46};
  CHECK(model.independentIndices() == independent);
  const auto chassis = model.spatialBody("chassis");
  CHECK(chassis.pointIndex == 0);
  CHECK(chassis.xAxisIndex == 6);
  CHECK(chassis.yAxisIndex == 9);
  CHECK(chassis.zAxisIndex == 12);
}

TEST_CASE("vehicle: constraint derivatives match central differences", "[vehicle][derivatives]") {
  const VehicleModel model = steeredModel(0.7);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const int n = L::n, m = L::m;
  for (int trial = 0; trial < 8; ++trial) {
    const auto state = vt::randomState(model, rng, 0.3 + 0.45 * trial, trial % 3 != 0);
    // Random q and v off the manifold too, so that nothing relies on Φ = 0.
    Eigen::VectorXd q = state.q, qp = state.qp;
    if (trial % 2 == 1)
      for (int i = 0; i < n; ++i) {
        q[i] += 0.05 * unit(rng);
        qp[i] += 0.5 * unit(rng);
      }
    auto phi = [&](const Eigen::VectorXd& x) {
      Eigen::VectorXd out(m);
      model.constraints(x, out);
      return out;
    };
    Eigen::MatrixXd J(m, n), Jdot(m, n), vtj(m, n);
    model.constraintJacobian(q, J);
    CHECK(vt::relativeError(J, vt::jacobianFD(phi, q, 1e-6)) < 1e-8);

    // Φ̇q(q, v) = d/dε Φq(q + ε v).
    model.constraintJacobianDot(q, qp, Jdot);
    Eigen::MatrixXd Jp(m, n), Jm(m, n);
    const double h = 1e-6;
    model.constraintJacobian(q + h * qp, Jp);
    model.constraintJacobian(q - h * qp, Jm);
    CHECK(vt::relativeError(Jdot, (Jp - Jm) / (2.0 * h)) < 1e-7);

    // Φ̇q q̇ is Φ̇q(q, q̇)·q̇, and its q-derivative with q̇ fixed.
    Eigen::VectorXd velocityTerm(m);
    model.constraintJacobianDotTimesVelocity(q, qp, velocityTerm);
    CHECK(vt::relativeError(velocityTerm, Jdot * qp) < 1e-12);
    auto term = [&](const Eigen::VectorXd& x) {
      Eigen::VectorXd out(m);
      model.constraintJacobianDotTimesVelocity(x, qp, out);
      return out;
    };
    model.velocityTermJacobian(q, qp, vtj);
    CHECK(vt::relativeError(vtj, vt::jacobianFD(term, q, 1e-6)) < 1e-7);

    // The sparse values are the dense matrices, and the pattern holds every non-zero.
    const auto pattern = model.constraintJacobianPattern();
    Eigen::VectorXd values(static_cast<Eigen::Index>(pattern.size()));
    model.constraintJacobianValues(q, values);
    CHECK((dense(pattern, values) - J).cwiseAbs().maxCoeff() == 0.0);
    model.constraintJacobianDotValues(q, qp, values);
    CHECK((dense(pattern, values) - Jdot).cwiseAbs().maxCoeff() == 0.0);
  }
}

TEST_CASE("vehicle: the driving terms are b(t) and its derivatives", "[vehicle][derivatives]") {
  for (double ackermann : {0.0, 1.0, 4.0}) {
    const VehicleModel model = steeredModel(ackermann);
    const int m = L::m;
    Eigen::VectorXd b(m), bd(m), bdd(m), bp(m), bm(m), bdp(m), bdm(m), unused(m);
    for (double t : {0.2, 0.9, 1.2, 2.1, 3.3}) {  // inside segments of the table (no knots)
      const double h = 1e-5;
      model.drivingTerms(t, b, bd, bdd);
      model.drivingTerms(t + h, bp, bdp, unused);
      model.drivingTerms(t - h, bm, bdm, unused);
      CHECK(((bp - bm) / (2.0 * h) - bd).cwiseAbs().maxCoeff() < 1e-8);
      CHECK(((bdp - bdm) / (2.0 * h) - bdd).cwiseAbs().maxCoeff() < 1e-6);
      // Only the two steering rows are driven.
      for (int r = 0; r < m; ++r)
        if (r != L::steeringRow(0) && r != L::steeringRow(1)) CHECK(b[r] == 0.0);
    }
  }
}

TEST_CASE("vehicle: after the position problem Φ(q) = b(t) at a random steering angle", "[vehicle]") {
  const VehicleModel model = steeredModel(1.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> time(0.0, 4.0);
  mbobs::Kinematics kinematics(model);
  const int m = L::m;
  Eigen::VectorXd phi(m), b(m), bd(m), bdd(m);
  for (int trial = 0; trial < 10; ++trial) {
    const double t = time(rng);
    // Start from the pose at t = 0 (straight wheels): the solver must steer them.
    Eigen::VectorXd q = vt::poseFromIndependent(model, vt::randomState(model, rng, 0.0).q(model.independentIndices()), 0.0);
    kinematics.setTime(t);
    const auto report = kinematics.solvePosition(q);
    REQUIRE(report.converged);
    model.constraints(q, phi);
    model.drivingTerms(t, b, bd, bdd);
    CHECK((phi - b).cwiseAbs().maxCoeff() < 1e-12);
    const Eigen::Vector3d u = q.segment<3>(L::u), v = q.segment<3>(L::v), w = q.segment<3>(L::w);
    for (int k = 0; k < 4; ++k) {
      double delta, rate, acceleration;
      model.steeringAngle(k, t, delta, rate, acceleration);
      const Eigen::Vector3d a = q.segment<3>(L::axis(k));
      CHECK(a.norm() == Approx(1.0).margin(1e-12));
      CHECK(std::abs(a.dot(w)) < 1e-12);
      // The axis is v turned by δ_k about w (positive δ: steering left).
      CHECK(std::atan2(-a.dot(u), a.dot(v)) == Approx(delta).margin(1e-12));
    }
    // Full Ackermann: the inner wheel (left in a left turn) steers more.
    double left, right, unused;
    model.steeringAngle(0, t, left, unused, unused);
    model.steeringAngle(1, t, right, unused, unused);
    const double mean = model.maneuver().at(t).steering;
    if (mean > 1e-3) CHECK(left > right);
    if (mean < -1e-3) CHECK(right < left);
    if (std::abs(mean) > 1e-3) CHECK(std::abs(left) != std::abs(right));
  }
}

TEST_CASE("vehicle: the knuckle's spin about its axis is w'·(a × w)", "[vehicle]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    // A chassis orientation, a steering angle, the chassis' angular velocity and the steering rate.
    const Eigen::Matrix3d A = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    const double delta = 0.5 * unit(rng), deltaRate = unit(rng);
    const Eigen::Vector3d omegaChassis(unit(rng), unit(rng), unit(rng));
    const Eigen::Vector3d w = A.col(2);
    const Eigen::Vector3d a = -std::sin(delta) * A.col(0) + std::cos(delta) * A.col(1);
    // The knuckle turns with the chassis and about w relative to it.
    const Eigen::Vector3d omegaKnuckle = omegaChassis + deltaRate * w;
    const Eigen::Vector3d aDot = omegaKnuckle.cross(a), wDot = omegaChassis.cross(w);
    CHECK(wDot.dot(a.cross(w)) == Approx(omegaKnuckle.dot(a)).margin(1e-14));
    CHECK(aDot.dot(w) + a.dot(wDot) == Approx(0.0).margin(1e-14));  // the motion keeps a·w = 0
  }
  // The same on the model's own velocities: the front knuckles' ω·a from the chassis' angular
  // velocity (v̇·w, ẇ·u, u̇·v) and the steering rate.
  const VehicleModel model = steeredModel(0.5);
  std::mt19937 rng2(8);
  for (int trial = 0; trial < 5; ++trial) {
    const auto s = vt::randomState(model, rng2, 1.0 + 0.3 * trial);
    const Eigen::Vector3d u = s.q.segment<3>(L::u), v = s.q.segment<3>(L::v), w = s.q.segment<3>(L::w);
    const Eigen::Vector3d ud = s.qp.segment<3>(L::u), vd = s.qp.segment<3>(L::v), wd = s.qp.segment<3>(L::w);
    const Eigen::Vector3d omegaBody(vd.dot(w), wd.dot(u), ud.dot(v));
    const Eigen::Vector3d omega = omegaBody.x() * u + omegaBody.y() * v + omegaBody.z() * w;
    for (int k = 0; k < 2; ++k) {
      double delta, rate, acceleration;
      model.steeringAngle(k, s.t, delta, rate, acceleration);
      const Eigen::Vector3d a = s.q.segment<3>(L::axis(k));
      const Eigen::Vector3d knuckle = omega + rate * w;
      CHECK(wd.dot(a.cross(w)) == Approx(knuckle.dot(a)).margin(1e-10));
      // And ȧ = ω_knuckle × a on the manifold.
      CHECK((s.qp.segment<3>(L::axis(k)) - knuckle.cross(a)).norm() < 1e-9);
    }
  }
}

// ∂q̇/∂z, ∂q̈/∂z, ∂q̈/∂ż along the manifold Φ(q) = b(t) (the steering constraint rheonomic)
// against central differences of the position, velocity and acceleration problems: the
// kinematic derivatives use Φ̇q(q, a) b = Φ̇q(q, b) a, which holds for any Φ (its Hessian is
// symmetric), to form all f columns of ∂q̈/∂z in one product.
TEST_CASE("vehicle: the kinematic derivatives match central differences on the steered manifold",
          "[vehicle][derivatives]") {
  const VehicleModel model = steeredModel(1.0);
  const int n = model.coordinateCount(), f = model.dofCount();
  const auto& ind = model.independentIndices();
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  mbobs::Kinematics kinematics(model);
  for (int trial = 0; trial < 3; ++trial) {
    const double t = 1.0 + trial;  // steering ramped in: b, ḃ, b̈ non-zero
    kinematics.setTime(t);
    Eigen::VectorXd q = vt::poseFromIndependent(model, vt::randomState(model, rng, 0.0).q(ind), 0.0);
    REQUIRE(kinematics.solvePosition(q).converged);
    Eigen::VectorXd z(f), zp(f), zpp(f);
    for (int i = 0; i < f; ++i) {
      z[i] = q[ind[static_cast<std::size_t>(i)]];
      zp[i] = unit(rng);
      zpp[i] = 3.0 * unit(rng);
    }
    // (q, q̇, q̈) at (z, ż, z̈), from the current q as the first guess.
    auto point = [&](const Eigen::VectorXd& zz, const Eigen::VectorXd& zzp, Eigen::VectorXd& qq, Eigen::VectorXd& qqp,
                     Eigen::VectorXd& qqpp) {
      qq = q;
      for (int i = 0; i < f; ++i) qq[ind[static_cast<std::size_t>(i)]] = zz[i];
      REQUIRE(kinematics.solvePosition(qq).converged);
      qqp.resize(n);
      qqpp.resize(n);
      kinematics.solveVelocity(zzp, qqp);
      kinematics.solveAcceleration(qqp, zpp, qqpp);
    };
    Eigen::VectorXd q0, qp0, qpp0;
    point(z, zp, q0, qp0, qpp0);
    mbobs::KinematicDerivatives derivatives(model);
    derivatives.compute(q0, qp0, qpp0, t);
    const double h = 1e-6;
    Eigen::MatrixXd dqpDz(n, f), dqppDz(n, f), dqppDzp(n, f);
    Eigen::VectorXd qa, qpa, qppa, qb, qpb, qppb;
    for (int i = 0; i < f; ++i) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(f);
      e[i] = h;
      point(z + e, zp, qa, qpa, qppa);
      point(z - e, zp, qb, qpb, qppb);
      dqpDz.col(i) = (qpa - qpb) / (2 * h);
      dqppDz.col(i) = (qppa - qppb) / (2 * h);
      point(z, zp + e, qa, qpa, qppa);
      point(z, zp - e, qb, qpb, qppb);
      dqppDzp.col(i) = (qppa - qppb) / (2 * h);
    }
    auto relative = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
      return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
    };
    INFO("trial " << trial << " at t = " << t);
    CHECK(relative(derivatives.velocityByPosition(), dqpDz) < 1e-6);
    CHECK(relative(derivatives.accelerationByPosition(), dqppDz) < 1e-6);
    CHECK(relative(derivatives.accelerationByVelocity(), dqppDzp) < 1e-6);
  }
}

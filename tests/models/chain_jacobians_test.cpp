// The scalable mechanisms (nbar-chain, pendulum-chain): every analytic derivative against
// central finite differences at random consistent states for several N, and their sparse
// structure (patterns and values) against the dense methods.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <set>

#include "mbobs/kinematics.hpp"
#include "support/finite_difference.hpp"
#ifdef HAVE_MBOBS_MODEL_NBAR_CHAIN
#include "nbar_chain.hpp"
#endif
#ifdef HAVE_MBOBS_MODEL_PENDULUM_CHAIN
#include "pendulum_chain.hpp"
#endif

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// |a − fd| ≤ tol·max(1, |fd|) entry by entry; reports the worst entry.
void expectClose(const MatrixXd& analytic, const MatrixXd& numeric, const std::string& what,
                 double tolerance = 1e-6) {
  REQUIRE(analytic.rows() == numeric.rows());
  REQUIRE(analytic.cols() == numeric.cols());
  double worst = 0.0;
  Eigen::Index wi = 0, wj = 0;
  for (Eigen::Index i = 0; i < analytic.rows(); ++i)
    for (Eigen::Index j = 0; j < analytic.cols(); ++j) {
      const double e = std::abs(analytic(i, j) - numeric(i, j)) / std::max(1.0, std::abs(numeric(i, j)));
      if (e > worst) {
        worst = e;
        wi = i;
        wj = j;
      }
    }
  INFO(what << ": worst scaled error " << worst << " at (" << wi << ", " << wj << ")");
  CHECK(worst <= tolerance);
}


bool nearBranchSwitch(double angle) { return std::abs(std::abs(std::sin(angle)) - 0.7) < 0.05; }

MatrixXd fromPattern(const mbobs::SparsityPattern& p, const VectorXd& values) {
  MatrixXd out = MatrixXd::Zero(p.rows, p.cols);
  for (std::size_t k = 0; k < p.size(); ++k) out(p.row[k], p.col[k]) = values[static_cast<Eigen::Index>(k)];
  return out;
}

// The sparse values equal the dense matrix on the pattern, and the dense matrix has nothing
// outside it.
void checkSparse(const mbobs::SparsityPattern& p, const VectorXd& values, const MatrixXd& dense,
                 const std::string& what) {
  INFO(what);
  REQUIRE(p.rows == dense.rows());
  REQUIRE(p.cols == dense.cols());
  std::set<std::pair<int, int>> unique;
  for (std::size_t k = 0; k < p.size(); ++k) unique.emplace(p.row[k], p.col[k]);
  CHECK(unique.size() == p.size());
  CHECK((fromPattern(p, values) - dense).lpNorm<Eigen::Infinity>() == 0.0);
}

// All the derivative checks at one consistent state (q, q̇) and an arbitrary direction v.
void checkState(const mbobs::Model& model, const VectorXd& q, const VectorXd& qp, const VectorXd& v) {
  const int n = model.coordinateCount();
  const int m = model.constraintCount();
  auto phi = [&](const VectorXd& x) {
    VectorXd out(m);
    model.constraints(x, out);
    return out;
  };
  auto phiq = [&](const VectorXd& x) {
    MatrixXd out(m, n);
    model.constraintJacobian(x, out);
    return out;
  };
  const MatrixXd J = phiq(q);
  CHECK(phi(q).lpNorm<Eigen::Infinity>() <= 1e-11);
  CHECK((J * qp).lpNorm<Eigen::Infinity>() <= 1e-11);
  expectClose(J, mbobs_test::jacobianFD(phi, q), "Phi_q");

  for (const VectorXd* w : {&v, &qp}) {
    const double h = 1e-6;
    const MatrixXd fd = (phiq(q + h * *w) - phiq(q - h * *w)) / (2.0 * h);
    MatrixXd dot(m, n);
    model.constraintJacobianDot(q, *w, dot);
    expectClose(dot, fd, w == &v ? "dPhi_q/dt along v" : "dPhi_q/dt along qp");
  }

  MatrixXd dot(m, n);
  model.constraintJacobianDot(q, qp, dot);
  VectorXd velocityTerm(m);
  model.constraintJacobianDotTimesVelocity(q, qp, velocityTerm);
  expectClose(velocityTerm, dot * qp, "Phi_q_dot * qp", 1e-12);

  auto term = [&](const VectorXd& x) {
    VectorXd out(m);
    model.constraintJacobianDotTimesVelocity(x, qp, out);
    return out;
  };
  MatrixXd termJacobian(m, n);
  model.velocityTermJacobian(q, qp, termJacobian);
  expectClose(termJacobian, mbobs_test::jacobianFD(term, q), "d(Phi_q_dot qp)/dq");

  const double t = 0.3;
  auto forcesOfQ = [&](const VectorXd& x) {
    VectorXd out(n);
    model.forces(x, qp, t, out);
    return out;
  };
  auto forcesOfQp = [&](const VectorXd& x) {
    VectorXd out(n);
    model.forces(q, x, t, out);
    return out;
  };
  MatrixXd K(n, n), C(n, n);
  model.forceJacobians(q, qp, t, K, C);
  expectClose(K, -mbobs_test::jacobianFD(forcesOfQ, q), "K = -dQ/dq");
  expectClose(C, -mbobs_test::jacobianFD(forcesOfQp, qp), "C = -dQ/dqp");

  // The potential is the one of the conservative forces: Q(q, 0) + ∂V/∂q = 0 on the point
  // coordinates and the angles alike (no damping at zero velocity).
  auto potential = [&](const VectorXd& x) { return VectorXd::Constant(1, model.potentialEnergy(x)); };
  VectorXd Q0(n);
  model.forces(q, VectorXd::Zero(n), t, Q0);
  expectClose(-mbobs_test::jacobianFD(potential, q).transpose(), Q0, "Q = -dV/dq at rest", 1e-6);

  // Sparse structure.
  REQUIRE(model.hasSparseStructure());
  const auto jp = model.constraintJacobianPattern();
  VectorXd values(static_cast<Eigen::Index>(jp.size()));
  model.constraintJacobianValues(q, values);
  checkSparse(jp, values, J, "Phi_q on its pattern");
  model.constraintJacobianDotValues(q, v, values);
  model.constraintJacobianDot(q, v, dot);
  checkSparse(jp, values, dot, "Phi_q_dot(q, v) on the pattern of Phi_q");
  const auto mp = model.massMatrixPattern();
  VectorXd massValues(static_cast<Eigen::Index>(mp.size()));
  model.massMatrixValues(q, massValues);
  MatrixXd M(n, n);
  model.massMatrix(q, M);
  checkSparse(mp, massValues, M, "M on its pattern");
  CHECK((M - M.transpose()).lpNorm<Eigen::Infinity>() == 0.0);
  const auto fp = model.forceJacobianPattern();
  VectorXd kValues(static_cast<Eigen::Index>(fp.size())), cValues(static_cast<Eigen::Index>(fp.size()));
  model.forceJacobianValues(q, qp, t, kValues, cValues);
  checkSparse(fp, kValues, K, "K on its pattern");
  checkSparse(fp, cValues, C, "C on its pattern");
}

}  // namespace

#ifdef HAVE_MBOBS_MODEL_NBAR_CHAIN
TEST_CASE("nbar-chain: derivatives match finite differences at random states", "[models][chains]") {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> angle(-std::numbers::pi + 0.3, -0.3);
  int xBranch = 0, yBranch = 0;
  for (int links : {2, 3, 7, 16}) {
    for (int trial = 0; trial < 4; ++trial) {
      mbobs::models::NBarChainParameters p(links);
      do p.initialAngle = angle(rng);
      while (nearBranchSwitch(p.initialAngle));
      ++(std::abs(std::sin(p.initialAngle)) < 0.7 ? yBranch : xBranch);
      for (auto& d : p.couplerLengths) d = 0.4 + 0.3 * (unit(rng) + 1.0);
      for (auto& mass : p.rodMasses) mass = 1.0 + 0.5 * unit(rng);
      for (auto& mass : p.couplerMasses) mass = 0.6 + 0.3 * unit(rng);
      p.damping = 2.0;  // (no constant torque: its work is not in the potential checked below)
      const mbobs::models::NBarChain model(p);
      INFO("links " << links << " trial " << trial << " theta " << p.initialAngle);
      mbobs::Kinematics kinematics(model);
      VectorXd q = model.initialPositionGuess();
      REQUIRE(kinematics.solvePosition(q).converged);
      VectorXd qp(model.coordinateCount());
      kinematics.solveVelocity(VectorXd::Constant(1, 2.0 * unit(rng)), qp);
      VectorXd v(model.coordinateCount());
      for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = unit(rng);
      checkState(model, q, qp, v);
    }
  }
  CHECK(xBranch > 0);
  CHECK(yBranch > 0);
}

TEST_CASE("nbar-chain: sizes, bodies, parameters and model errors", "[models][chains]") {
  const auto p = mbobs::models::NBarChainParameters::fromJson(
      {{"links", 64}, {"rod_lengths_m", 0.8}, {"gravity_m_s2", -9.80665}});
  const mbobs::models::NBarChain model(p);
  CHECK(model.coordinateCount() == 129);
  CHECK(model.constraintCount() == 128);
  CHECK(model.dofCount() == 1);
  CHECK(model.independentIndices() == std::vector<int>{128});
  CHECK(model.planarBody("link64").second.xIndex == 126);
  CHECK(model.planarBody("link1").angleIndex == 128);
  CHECK(model.planarBody("coupler63").first.xIndex == 124);
  CHECK(mbobs::models::NBarChainParameters::fromJson(model.parameters()).rodLengths == p.rodLengths);
  CHECK_THROWS_AS(mbobs::models::NBarChainParameters::fromJson({{"links", 1}}), mbobs::InputError);
  CHECK_THROWS_AS(mbobs::models::NBarChainParameters::fromJson({{"links", 3}, {"rod_lengths_m", {1.0, 2.0}}}),
                  mbobs::InputError);
  CHECK_THROWS_AS(mbobs::models::NBarChainParameters::fromJson({{"lenghts", 1.0}}), mbobs::InputError);
  mbobs::ModelErrors errors;
  errors.kinds = {mbobs::ModelErrors::Kind::gravity, mbobs::ModelErrors::Kind::initialPosition};
  const auto bad = model.withErrors(errors);
  const auto badParameters = mbobs::models::NBarChainParameters::fromJson(bad->parameters());
  CHECK(badParameters.gravity == Approx(-8.80665));
  CHECK(badParameters.initialAngle == Approx(p.initialAngle + std::numbers::pi / 16.0));
}
#endif

#ifdef HAVE_MBOBS_MODEL_PENDULUM_CHAIN
TEST_CASE("pendulum-chain: derivatives match finite differences at random states", "[models][chains]") {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  int xBranch = 0, yBranch = 0;
  for (int links : {1, 2, 5, 12}) {
    for (int trial = 0; trial < 4; ++trial) {
      mbobs::models::PendulumChainParameters p(links);
      for (int k = 0; k < links; ++k) {
        auto& a = p.initialAngles[static_cast<std::size_t>(k)];
        do a = angle(rng);
        while (nearBranchSwitch(a));
        ++(std::abs(std::sin(a)) < 0.7 ? yBranch : xBranch);
        p.lengths[static_cast<std::size_t>(k)] = 0.5 + 0.4 * (unit(rng) + 1.0);
        p.masses[static_cast<std::size_t>(k)] = 1.0 + 0.5 * unit(rng);
        p.initialAngularVelocities[static_cast<std::size_t>(k)] = 2.0 * unit(rng);
      }
      p.fixedPoint = {0.3, -0.2};
      p.jointStiffness = 4.0;
      p.jointDamping = 0.7;
      const mbobs::models::PendulumChain model(p);
      INFO("links " << links << " trial " << trial);
      mbobs::Kinematics kinematics(model);
      VectorXd q = model.initialPositionGuess();
      REQUIRE(kinematics.solvePosition(q).converged);
      VectorXd qp(model.coordinateCount());
      kinematics.solveVelocity(model.initialIndependentVelocity(), qp);
      VectorXd v(model.coordinateCount());
      for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = unit(rng);
      checkState(model, q, qp, v);
    }
  }
  CHECK(xBranch > 0);
  CHECK(yBranch > 0);
}

TEST_CASE("pendulum-chain: sizes, bodies, parameters and model errors", "[models][chains]") {
  const auto p = mbobs::models::PendulumChainParameters::fromJson(
      {{"links", 64}, {"link_masses_kg", 0.5}, {"joint_damping_N_m_s_rad", 0.1}});
  const mbobs::models::PendulumChain model(p);
  CHECK(model.coordinateCount() == 192);
  CHECK(model.constraintCount() == 128);
  CHECK(model.dofCount() == 64);
  CHECK(model.independentIndices()[63] == 191);
  CHECK(model.planarBody("link1").first.fixed);
  CHECK(model.planarBody("link64").first.xIndex == 186);
  CHECK(model.planarBody("link64").angleIndex == 191);
  CHECK(mbobs::models::PendulumChainParameters::fromJson(model.parameters()).masses == p.masses);
  CHECK_THROWS_AS(mbobs::models::PendulumChainParameters::fromJson({{"links", 0}}), mbobs::InputError);
  CHECK_THROWS_AS(mbobs::models::PendulumChainParameters::fromJson({{"link_lengths_m", -1.0}}),
                  mbobs::InputError);
  mbobs::ModelErrors errors;
  errors.kinds = {mbobs::ModelErrors::Kind::gravity, mbobs::ModelErrors::Kind::initialPosition};
  const auto bad = model.withErrors(errors);
  const auto badParameters = mbobs::models::PendulumChainParameters::fromJson(bad->parameters());
  CHECK(badParameters.gravity == Approx(-8.81));
  CHECK(badParameters.initialAngles[5] == Approx(p.initialAngles[5] + std::numbers::pi / 16.0));
  errors.kinds = {mbobs::ModelErrors::Kind::constantTorque};
  CHECK_THROWS_AS(model.withErrors(errors), mbobs::InputError);
}
#endif

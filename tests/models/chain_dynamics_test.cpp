// The scalable mechanisms in motion: constraints and energy over a few seconds of ALI3-P (dense
// and sparse paths), and checks against independent solutions: the parallel-rod chain is an
// exact one-DOF pendulum, and the double pendulum's small-oscillation frequencies have a closed
// form.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include <Eigen/Eigenvalues>

#include "mbobs/dynamics.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/simulation.hpp"
#ifdef HAVE_MBOBS_MODEL_NBAR_CHAIN
#include "nbar_chain.hpp"
#endif
#ifdef HAVE_MBOBS_MODEL_PENDULUM_CHAIN
#include "pendulum_chain.hpp"
#endif

namespace {

void checkConservative(const mbobs::Model& model, const std::string& formulation, double duration) {
  mbobs::Kinematics kinematics(model);
  const auto initial = mbobs::initialState(model, kinematics);
  auto stepper = mbobs::makeFormulation(model, formulation);
  const auto trajectory = mbobs::simulate(model, *stepper, initial, duration, 5e-3);
  INFO(model.name() << " n = " << model.coordinateCount() << " " << formulation << " (" << stepper->name()
                    << "): max |Phi| " << trajectory.maxPositionResidual() << ", max |Phi_q qp| "
                    << trajectory.maxVelocityResidual() << ", max acceleration residual "
                    << trajectory.maxAccelerationResidual() << ", energy drift "
                    << trajectory.relativeEnergyDrift());
  CHECK(trajectory.nonConvergedSteps == 0);
  CHECK(trajectory.maxPositionResidual() <= 1e-8);
  CHECK(trajectory.maxVelocityResidual() <= 1e-8);
  CHECK(trajectory.maxAccelerationResidual() <= 1e-6);
  CHECK(trajectory.relativeEnergyDrift() < 5e-3);
}

}  // namespace

#ifdef HAVE_MBOBS_MODEL_NBAR_CHAIN
TEST_CASE("nbar-chain: 3 s of free motion keep the constraints and the energy", "[models][chains]") {
  for (int links : {2, 8, 32}) {
    const mbobs::models::NBarChain model{mbobs::models::NBarChainParameters(links)};
    for (const std::string formulation : {"ali3p-dense", "ali3p-sparse"}) checkConservative(model, formulation, 3.0);
  }
}

TEST_CASE("nbar-chain: equal rods swing as one exact pendulum", "[models][chains]") {
  // All rods turn by θ and every coupler translates on a circle of radius L, so
  //   I θ̈ = g S cos θ,  I = Σ m_rod L²/3 + Σ m_coupler L²,  S = Σ m_rod L/2 + Σ m_coupler L,
  // integrated here by RK4 with a step 100 times smaller than the simulation's.
  for (int links : {2, 16}) {
    mbobs::models::NBarChainParameters p(links);
    p.couplerMasses.assign(static_cast<std::size_t>(links - 1), 0.7);
    p.rodMasses.assign(static_cast<std::size_t>(links), 1.3);
    const double L = p.rodLengths[0];
    const double I = links * 1.3 * L * L / 3.0 + (links - 1) * 0.7 * L * L;
    const double S = links * 1.3 * L / 2.0 + (links - 1) * 0.7 * L;
    const double g = p.gravity;
    const mbobs::models::NBarChain model(p);
    mbobs::Kinematics kinematics(model);
    const auto initial = mbobs::initialState(model, kinematics);
    mbobs::Ali3pOptions options;
    options.startFromGivenAcceleration = true;
    options.linearSolver = mbobs::LinearSolverChoice::sparse;
    auto stepper = mbobs::makeAli3p(model, options);
    const double dt = 1e-3, duration = 3.0;
    const auto trajectory = mbobs::simulate(model, *stepper, initial, duration, dt);

    auto rhs = [&](const Eigen::Vector2d& y) { return Eigen::Vector2d(y[1], g * S * std::cos(y[0]) / I); };
    Eigen::Vector2d y(p.initialAngle, 0.0);
    const int substeps = 100;
    const double h = dt / substeps;
    double worst = 0.0;
    const int theta = 2 * links;
    for (std::size_t row = 1; row < trajectory.size(); ++row) {
      for (int k = 0; k < substeps; ++k) {
        const Eigen::Vector2d k1 = rhs(y), k2 = rhs(y + 0.5 * h * k1), k3 = rhs(y + 0.5 * h * k2),
                              k4 = rhs(y + h * k3);
        y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      }
      worst = std::max(worst, std::abs(trajectory.q(static_cast<Eigen::Index>(row), theta) - y[0]));
    }
    INFO("links " << links << ": max |theta - theta_exact| over 3 s at 1 ms = " << worst << " rad");
    CHECK(worst < 2e-4);
    CHECK(trajectory.nonConvergedSteps == 0);
  }
}
#endif

#ifdef HAVE_MBOBS_MODEL_PENDULUM_CHAIN
TEST_CASE("pendulum-chain: 3 s of free motion keep the constraints and the energy", "[models][chains]") {
  for (int links : {2, 8, 24}) {
    mbobs::models::PendulumChainParameters p(links);
    p.jointStiffness = 2.0;  // a conservative joint spring, so the potential includes it
    const mbobs::models::PendulumChain model(p);
    for (const std::string formulation : {"ali3p-dense", "ali3p-sparse"}) checkConservative(model, formulation, 3.0);
  }
}

TEST_CASE("pendulum-chain: the double pendulum's small oscillations have the closed-form frequencies",
          "[models][chains]") {
  // Two uniform rods, angles φ1, φ2 from the downward vertical (θ = φ − π/2). Linearized:
  //   M = [ m1 L1²/3 + m2 L1²   m2 L1 L2/2 ]      K = |g| diag(m1 L1/2 + m2 L1, m2 L2/2)
  //       [ m2 L1 L2/2          m2 L2²/3   ]
  // and the modes solve K v = ω² M v. Released along a mode shape with a tiny amplitude, the
  // simulated φ1 must oscillate with that mode's period.
  const double m1 = 1.5, m2 = 0.8, L1 = 1.2, L2 = 0.7, g = 9.81;
  Eigen::Matrix2d M, K;
  M << m1 * L1 * L1 / 3.0 + m2 * L1 * L1, m2 * L1 * L2 / 2.0, m2 * L1 * L2 / 2.0, m2 * L2 * L2 / 3.0;
  K << g * (m1 * L1 / 2.0 + m2 * L1), 0.0, 0.0, g * m2 * L2 / 2.0;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> modes(K, M);
  for (int mode = 0; mode < 2; ++mode) {
    const double omega = std::sqrt(modes.eigenvalues()[mode]);
    const Eigen::Vector2d shape = modes.eigenvectors().col(mode).normalized() * 1e-3;
    mbobs::models::PendulumChainParameters p(2);
    p.lengths = {L1, L2};
    p.masses = {m1, m2};
    p.gravity = -g;
    p.initialAngles = {-std::numbers::pi / 2 + shape[0], -std::numbers::pi / 2 + shape[1]};
    const mbobs::models::PendulumChain model(p);
    mbobs::Kinematics kinematics(model);
    const auto initial = mbobs::initialState(model, kinematics);
    mbobs::Ali3pOptions options;
    options.startFromGivenAcceleration = true;
    auto stepper = mbobs::makeAli3p(model, options);
    const double dt = 5e-4;
    const double period = 2.0 * std::numbers::pi / omega;
    const auto trajectory = mbobs::simulate(model, *stepper, initial, 6.0 * period, dt);
    // Upward zero crossings of φ1, linearly interpolated.
    std::vector<double> crossings;
    for (Eigen::Index row = 1; row < static_cast<Eigen::Index>(trajectory.size()); ++row) {
      const double a = trajectory.q(row - 1, 2) + std::numbers::pi / 2;
      const double b = trajectory.q(row, 2) + std::numbers::pi / 2;
      if (a < 0.0 && b >= 0.0) crossings.push_back(trajectory.t[static_cast<std::size_t>(row - 1)] + dt * a / (a - b));
    }
    REQUIRE(crossings.size() >= 4);
    const double measured = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
    INFO("mode " << mode << ": closed-form period " << period << " s, simulated " << measured << " s");
    CHECK(std::abs(measured - period) / period < 1e-3);
  }
}
#endif

// Driving (rheonomic) constraints Φ(q) = b(t): the bead on a rod rotating at a constant rate
// (support/bead_on_rotating_rod.hpp), s(t) = s₀ cosh(ω t), through the engine's formulations.
#include <cmath>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "mbobs/dynamics.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/simulation.hpp"
#include "support/bead_on_rotating_rod.hpp"

TEST_CASE("driving constraints: bead on a rod rotating at a constant rate", "[core][driving]") {
  const double omega = 2.0, s0 = 0.5, dt = 1e-3, duration = 1.0;
  mbobs_test::BeadOnRotatingRod model(omega, s0);
  mbobs::Kinematics kinematics(model);
  const auto initial = mbobs::initialState(model, kinematics);
  CHECK(initial.qp[2] == Approx(omega).epsilon(0).margin(1e-12));  // θ̇ from ḃ
  CHECK(initial.qpp[3] == Approx(omega * omega * s0).epsilon(0).margin(1e-9));  // s̈ = ω² s

  mbobs::Ali3pOptions accurate;
  accurate.startFromGivenAcceleration = true;
  std::vector<std::pair<std::string, std::unique_ptr<mbobs::TimeStepper>>> steppers;
  steppers.emplace_back("matrixr", mbobs::makeFormulation(model, "matrixr"));
  steppers.emplace_back("lagrange-baumgarte", mbobs::makeFormulation(model, "lagrange-baumgarte"));
  steppers.emplace_back("ali3p", mbobs::makeAli3p(model, accurate));
  for (auto& [label, stepper] : steppers) {
    INFO(label);
    const auto trajectory = mbobs::simulate(model, *stepper, initial, duration, dt);
    const auto last = static_cast<Eigen::Index>(trajectory.size() - 1);
    CHECK(trajectory.q(last, 2) == Approx(omega * duration).epsilon(0).margin(1e-8));
    CHECK(trajectory.q(last, 3) == Approx(s0 * std::cosh(omega * duration)).epsilon(1e-5));
    CHECK(trajectory.qp(last, 3) ==
          Approx(s0 * omega * std::sinh(omega * duration)).epsilon(1e-5));
    CHECK(trajectory.maxPositionResidual() < 1e-8);
    CHECK(trajectory.maxVelocityResidual() < 1e-8);
  }
}

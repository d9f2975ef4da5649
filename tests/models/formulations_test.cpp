#include <catch2/catch.hpp>

#include "fourbar.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/simulation.hpp"

TEST_CASE("four-bar: 10 s of free motion keeps constraints and energy", "[formulations]") {
  mbobs::models::FourBar model;
  mbobs::Kinematics kinematics(model);
  const auto initial = mbobs::initialState(model, kinematics);
  for (const std::string formulation : {"ali3p", "matrixr"}) {
    INFO(formulation);
    auto stepper = mbobs::makeFormulation(model, formulation);
    const auto trajectory = mbobs::simulate(model, *stepper, initial, 10.0, 5e-3);
    WARN(formulation << " maxPhi " << trajectory.maxPositionResidual() << " maxVel "
                     << trajectory.maxVelocityResidual() << " maxAcc "
                     << trajectory.maxAccelerationResidual() << " drift "
                     << trajectory.relativeEnergyDrift() << " nonconv "
                     << trajectory.nonConvergedSteps);
    CHECK(trajectory.maxPositionResidual() <= 1e-8);
    CHECK(trajectory.maxVelocityResidual() <= 1e-8);
    CHECK(trajectory.relativeEnergyDrift() < 0.01);
    CHECK(trajectory.nonConvergedSteps == 0);
  }
}

// ALI3-P hands the constraint Jacobian it ended a step with to filters that linearise at the
// state it returned (TimeStepper::lastConstraintJacobian): it is that of q to the step's
// tolerance, q̇ lies in its null space, R built on it (Kinematics::setConfiguration(q, Φq)) is the
// R of q to within the same order, and there is none before a step, after reset() and on the
// sparse path, whose values live on the pattern.
#include <catch2/catch.hpp>

#include "fourbar.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/simulation.hpp"
#ifdef MBOBS_HAVE_FIVEBAR
#include "fivebar.hpp"
#endif

namespace {

void checkStepperJacobian(const mbobs::Model& model) {
  INFO("model " << model.name());
  mbobs::Kinematics kinematics(model);
  auto state = mbobs::initialState(model, kinematics);
  auto stepper = mbobs::makeAli3p(model);
  CHECK(stepper->lastConstraintJacobian() == nullptr);
  mbobs::Kinematics fresh(model), reused(model);
  const int m = model.constraintCount(), n = model.coordinateCount();
  for (int step = 0; step < 200; ++step) {
    REQUIRE(stepper->step(state, 0.005).converged);
    const Eigen::MatrixXd* last = stepper->lastConstraintJacobian();
    REQUIRE(last != nullptr);
    REQUIRE(last->rows() == m);
    REQUIRE(last->cols() == n);
    Eigen::MatrixXd atQ(m, n);
    model.constraintJacobian(state.q, atQ);
    // One Newton correction (‖Δq‖ ≤ 1e-10 m) from q: the Jacobians differ by that order.
    CHECK((*last - atQ).cwiseAbs().maxCoeff() <= 1e-8 * atQ.cwiseAbs().maxCoeff());
    // The velocity projection used it.
    CHECK((*last * state.qp).cwiseAbs().maxCoeff() <= 1e-8 * state.qp.norm());
    fresh.setConfiguration(state.q);
    reused.setConfiguration(state.q, *last);
    CHECK((reused.R() - fresh.R()).cwiseAbs().maxCoeff() <= 1e-7 * fresh.R().cwiseAbs().maxCoeff());
    CHECK((*last * reused.R()).cwiseAbs().maxCoeff() <= 1e-12 * atQ.cwiseAbs().maxCoeff() * reused.R().cwiseAbs().maxCoeff());
  }
  stepper->reset();
  CHECK(stepper->lastConstraintJacobian() == nullptr);
  // A Jacobian of the wrong shape is refused with the sizes named.
  CHECK_THROWS_WITH(reused.setConfiguration(state.q, Eigen::MatrixXd::Zero(m + 1, n)),
                    Catch::Contains("given, expected"));
}

}  // namespace

TEST_CASE("ALI3-P's last constraint Jacobian serves the filters' linearisation", "[models][dynamics]") {
  checkStepperJacobian(mbobs::models::FourBar());
#ifdef MBOBS_HAVE_FIVEBAR
  checkStepperJacobian(mbobs::models::FiveBar());
#endif
  // The sparse path keeps its Jacobian on the pattern: none is handed out.
  const mbobs::models::FourBar model;
  mbobs::Kinematics kinematics(model);
  auto state = mbobs::initialState(model, kinematics);
  mbobs::Ali3pOptions sparse;
  sparse.linearSolver = mbobs::LinearSolverChoice::sparse;
  auto stepper = mbobs::makeAli3p(model, sparse);
  REQUIRE(stepper->step(state, 0.005).converged);
  CHECK(stepper->lastConstraintJacobian() == nullptr);
}

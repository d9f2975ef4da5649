// No per-step evaluation of the vehicle allocates: the model's evaluations (forces, Jacobians,
// sparse values, mass, constraints, driving terms, outputs) and whole ALI3-P steps on the sparse
// path, on the plane and on the car-park mesh. malloc is interposed in this executable, so
// allocations anywhere (model, terrain, tyre, core, CHOLMOD, Eigen, the standard library) are
// counted while `counting` is set.
#include <atomic>
#include <cstdlib>

#include <catch2/catch.hpp>

#include "mbobs/dynamics.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/simulation.hpp"
#include "support.hpp"

#include "support/malloc_counter.hpp"

using mbobs_test::allocations;
using mbobs_test::counting;

namespace {

namespace L = mbobs::vehicle::layout;

template <class F>
long count(F&& f) {
  allocations = 0;
  counting = true;
  f();
  counting = false;
  return allocations.load();
}

void check(const mbobs::vehicle::VehicleModel& model) {
  const int n = L::n, m = L::m;
  std::mt19937 rng(1);
  const auto s = vt::randomState(model, rng, 1.0);
  Eigen::VectorXd Q(n), phi(m), b(m), bd(m), bdd(m), term(m), out(static_cast<Eigen::Index>(model.outputNames().size()));
  Eigen::MatrixXd M(n, n), K(n, n), C(n, n), J(m, n);
  const auto jp = model.constraintJacobianPattern(), mp = model.massMatrixPattern(), fp = model.forceJacobianPattern();
  Eigen::VectorXd jv(static_cast<Eigen::Index>(jp.size())), mv(static_cast<Eigen::Index>(mp.size())),
      kv(static_cast<Eigen::Index>(fp.size())), cv(kv.size());
  const long evaluations = count([&] {
    for (int i = 0; i < 3; ++i) {
      model.forces(s.q, s.qp, s.t, Q);
      model.forceJacobians(s.q, s.qp, s.t, K, C);
      model.forceJacobianValues(s.q, s.qp, s.t, kv, cv);
      model.massMatrix(s.q, M);
      model.massMatrixValues(s.q, mv);
      model.constraints(s.q, phi);
      model.constraintJacobian(s.q, J);
      model.constraintJacobianValues(s.q, jv);
      model.constraintJacobianDotValues(s.q, s.qp, jv);
      model.constraintJacobianDot(s.q, s.qp, J);
      model.constraintJacobianDotTimesVelocity(s.q, s.qp, term);
      model.velocityTermJacobian(s.q, s.qp, J);
      model.drivingTerms(s.t, b, bd, bdd);
      model.outputs(s.q, s.qp, s.qpp, s.t, out);
      (void)model.potentialEnergy(s.q);
    }
  });
  CHECK(evaluations == 0);
  mbobs::Kinematics kinematics(model);
  mbobs::State state = mbobs::initialState(model, kinematics);
  auto stepper = mbobs::makeFormulation(model, "ali3p");
  REQUIRE(stepper->name() == "ali3p-sparse");
  stepper->reset();
  stepper->step(state, 0.004);  // the first step may size what the constructor could not
  const long steps = count([&] {
    for (int i = 0; i < 50; ++i) stepper->step(state, 0.004);
  });
  CHECK(steps == 0);
}

}  // namespace

TEST_CASE("vehicle: no evaluation and no sparse ALI3-P step allocates", "[vehicle][allocation]") {
  if (!MBOBS_COUNT_ALLOCATIONS) return;
  check(vt::makeModel({{"maneuver", vt::testManeuver()}}));
  check(vt::makeModel({{"maneuver", vt::testManeuver()},
                       {"terrain", {{"type", "mesh"}, {"survey", "carpark-survey.csv"}}},
                       {"base_directory", std::string(MBOBS_VEHICLE_SOURCE_DIR) + "/configs/terrain"}}));
}

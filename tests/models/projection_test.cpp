// The one-step projection of a filter's correction (Kinematics::projectPositionOnce): from
// q + R δz with Φd of q it moves the dependent coordinates exactly as projectPosition's first
// iteration does, leaves a residual that falls as |δz|³, and skips a point already on the manifold.
#include <catch2/catch.hpp>

#include "fourbar.hpp"
#include "mbobs/index_ops.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/simulation.hpp"
#ifdef MBOBS_HAVE_FIVEBAR
#include "fivebar.hpp"
#endif

namespace {

double residualNorm(const mbobs::Model& model, const Eigen::VectorXd& q) {
  Eigen::VectorXd phi(model.constraintCount());
  model.constraints(q, phi);
  return phi.norm();
}

void checkProjection(const mbobs::Model& model) {
  INFO("model " << model.name());
  mbobs::Kinematics kinematics(model);
  const Eigen::VectorXd q0 = mbobs::initialState(model, kinematics).q;
  kinematics.setConfiguration(q0);
  const int f = model.dofCount();
  double previous = 0.0;
  for (const double size : {1e-2, 5e-3, 2.5e-3}) {
    Eigen::VectorXd dz = Eigen::VectorXd::Constant(f, size);
    Eigen::VectorXd once = q0 + kinematics.R() * dz;
    Eigen::VectorXd reference = once;
    const double before = residualNorm(model, once);
    CHECK(kinematics.projectPositionOnce(once, 1e-13) == Approx(before).epsilon(1e-12));
    kinematics.projectPosition(reference, 1e-13, 1);
    CHECK((once - reference).cwiseAbs().maxCoeff() == 0.0);
    const double after = residualNorm(model, once);
    CHECK(after < 1e-2 * before);
    // Halving δz divides the residual left by about 8 (O(|δz|³)).
    if (previous > 0.0) CHECK(previous / after > 6.0);
    previous = after;
    // The independent coordinates are kept.
    for (const int k : model.independentIndices()) CHECK(once[k] == (q0 + kinematics.R() * dz)[k]);
  }
  Eigen::VectorXd onManifold = q0;
  kinematics.projectPositionOnce(onManifold, 1e-6);
  CHECK(onManifold == q0);
}

}  // namespace

TEST_CASE("projectPositionOnce: projectPosition's first step, third order in δz", "[models][kinematics]") {
  checkProjection(mbobs::models::FourBar());
#ifdef MBOBS_HAVE_FIVEBAR
  checkProjection(mbobs::models::FiveBar());
#endif
}

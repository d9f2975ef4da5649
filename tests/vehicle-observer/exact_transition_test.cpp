// errorEKF_EJ (errorEKF with the exact transition Jacobian) and its direct twin Direct_eEKF_FJ on
// the car-park drive, with the parameters of configs/comparison-vehicle.json (all 14 DOFs
// estimated, as the exact transition requires).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <catch2/catch.hpp>

#include "car_park_scenario.hpp"
#include "full_jacobian_transition.hpp"
#include "mbobs/dynamic_derivatives.hpp"

namespace {

struct Track {
  std::vector<Eigen::VectorXd> q;
  double horizontalRmse = 0.0, uncorrectedRmse = 0.0;
};

Track runFilter(const mbobs_test::CarParkScenario& scenario, int filterIndex) {
  const auto& g = scenario.g;
  auto filter = scenario.factory->filter(filterIndex);
  filter->initialize(scenario.factory->filterSetup(*scenario.model, scenario.sensors, filterIndex, 0));
  Track track;
  double squared = 0.0, uncorrectedSquared = 0.0;
  for (Eigen::Index i = 1; i <= g.steps(); ++i) {
    filter->step(scenario.readings[static_cast<std::size_t>(i - 1)]);
    const auto& s = filter->estimate();
    REQUIRE(s.q.allFinite());
    REQUIRE(s.qp.allFinite());
    track.q.push_back(s.q);
    squared += std::pow(s.q[0] - g.truth.q(i, 0), 2) + std::pow(s.q[1] - g.truth.q(i, 1), 2);
    uncorrectedSquared += std::pow(g.uncorrected.q(i, 0) - g.truth.q(i, 0), 2) +
                          std::pow(g.uncorrected.q(i, 1) - g.truth.q(i, 1), 2);
  }
  const double steps = static_cast<double>(g.steps());
  track.horizontalRmse = std::sqrt(squared / steps);
  track.uncorrectedRmse = std::sqrt(uncorrectedSquared / steps);
  return track;
}

int filterIndexOf(const mbobs::runner::Experiment& e, const std::string& plugin) {
  for (std::size_t f = 0; f < e.filters.size(); ++f)
    if (e.filters[f].plugin == plugin) return static_cast<int>(f);
  FAIL("configs/comparison-vehicle.json has no " << plugin);
  return -1;
}

double spectralRadius(const Eigen::MatrixXd& F) { return F.eigenvalues().cwiseAbs().maxCoeff(); }

/// The spectral radii of the two transitions of the DOF errors [δz; δż] over Δt at a state of the
/// truth: the exact Jacobian's Taylor step (errorEKF_EJ) and the trapezoidal rule on the same
/// A = [0 I; ∂z̈/∂z ∂z̈/∂ż] (errorEKF's "transition": "dynamic").
std::pair<double, double> transitionRadii(const mbobs_test::CarParkScenario& scenario, Eigen::Index row, double dt) {
  const auto& model = *scenario.model;
  const Eigen::Index f = model.dofCount();
  mbobs::DynamicDerivatives derivatives(model);
  const Eigen::VectorXd q = scenario.g.truth.q.row(row).transpose(), qp = scenario.g.truth.qp.row(row).transpose();
  derivatives.compute(q, qp, scenario.g.truth.t[static_cast<std::size_t>(row)], Eigen::VectorXd::Zero(q.size()));
  Eigen::MatrixXd taylor = Eigen::MatrixXd::Identity(2 * f, 2 * f);
  taylor.topRightCorner(f, f).diagonal().setConstant(dt);
  mbobs::filters::addFullJacobianTerms(taylor, derivatives.byPosition(), derivatives.byVelocity(), dt);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * f, 2 * f);
  A.topRightCorner(f, f).setIdentity();
  A.bottomLeftCorner(f, f) = derivatives.byPosition();
  A.bottomRightCorner(f, f) = derivatives.byVelocity();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(2 * f, 2 * f);
  const Eigen::MatrixXd trapezoidal = (I - 0.5 * dt * A).partialPivLu().solve(I + 0.5 * dt * A);
  return {spectralRadius(taylor), spectralRadius(trapezoidal)};
}

}  // namespace

TEST_CASE("vehicle observer: errorEKF_EJ and Direct_eEKF_FJ track the car with their tuning of the comparison study",
          "[vehicle][observer][exact_transition]") {
  auto e = mbobs::runner::readExperimentFile(std::string(MBOBS_TEST_SOURCE_DIR) + "/configs/comparison-vehicle.json");
  e.duration = 3.0;
  const mbobs_test::CarParkScenario scenario(e, 0);  // Hall + GPS
  const Track ej = runFilter(scenario, filterIndexOf(e, "errorEKF_EJ"));
  const Track fj = runFilter(scenario, filterIndexOf(e, "Direct_eEKF_FJ"));
  double firstSteps = 0.0, largest = 0.0;
  for (std::size_t k = 0; k < ej.q.size(); ++k) {
    const double d = (ej.q[k] - fj.q[k]).lpNorm<Eigen::Infinity>();
    if (k < 10) firstSteps = std::max(firstSteps, d);
    largest = std::max(largest, d);
  }
  WARN("car park, Hall + GPS, " << e.duration << " s: horizontal RMSE errorEKF_EJ " << ej.horizontalRmse
                                << " m, Direct_eEKF_FJ " << fj.horizontalRmse << " m (uncorrected " << ej.uncorrectedRmse
                                << " m); largest |q| difference of the twins " << firstSteps << " over 10 steps, "
                                << largest << " over the drive");
  CHECK(ej.horizontalRmse < 0.7 * ej.uncorrectedRmse);
  CHECK(fj.horizontalRmse < 0.7 * fj.uncorrectedRmse);
  // The twins differ by round-off (X⁻ + Kν − X⁻ against Kν), as on the linkages, until the
  // unstable transition below amplifies it.
  CHECK(firstSteps < 1e-9);
}

TEST_CASE("vehicle observer: the exact Jacobian's Taylor step is unstable on the car at 4 ms, the trapezoidal rule is not",
          "[vehicle][observer][exact_transition]") {
  // Why errorEKF_EJ and Direct_eEKF_FJ are not the car's filters (docs/vehicle.md): the tyres'
  // slip makes the wheels' spin modes stiff (the rear wheels' λ ≈ −700 to −800 /s on this drive),
  // the explicit step maps such a mode to 1 + λΔt ≈ −2 at Δt = 4 ms (stable only below 2/|λ|,
  // 2.5 ms), so the errors' covariance along it grows and the twins' round-off differences with it.
  auto e = mbobs::runner::readExperimentFile(std::string(MBOBS_TEST_SOURCE_DIR) + "/configs/comparison-vehicle.json");
  e.duration = 3.0;
  const mbobs_test::CarParkScenario scenario(e, 0);
  for (const Eigen::Index row : {Eigen::Index{100}, Eigen::Index{400}, Eigen::Index{700}}) {
    const auto [taylor, trapezoidal] = transitionRadii(scenario, row, e.dt);
    WARN("t = " << scenario.g.truth.t[static_cast<std::size_t>(row)] << " s: spectral radius of the Taylor step "
                << taylor << ", of the trapezoidal rule " << trapezoidal);
    CHECK(taylor > 1.5);  // the errors along the stiffest mode more than grow by half each step
    // The trapezoidal rule maps every decaying mode inside the unit circle; what is left above 1
    // is the slow growth of the car's own motion (well under 1e-3 per step, 0.25 /s).
    CHECK(trapezoidal < 1.0 + 1e-3);
  }
}

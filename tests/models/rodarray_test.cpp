// configs/mechanisms/rodarray1dof.json, the toolbox's RodArray1dof: a double parallelogram whose
// third rod is a redundant constraint (7 rows of rank 6). The least-squares kinematics against
// the closed form (tips on circles of L = 1 about A, B, C, the coupler translating), R's
// null-space property, ALI3-P and matrix R against the exact pendulum it is: kinetic energy
// ½ J θ̇² with J = 3·mL²/3 + 2m·L² = 3 kg m², potential V = 35 sin θ J (g = −10, the rods' centres
// at L/2 sin θ, the coupler's at L sin θ), so 3 θ̈ = −35 cos θ. At θ = 0 and π every link lies
// on the ground line and Φq itself loses a rank (the coupler could turn about a tip to first
// order): a singular configuration of the mechanism, whatever the independent coordinate, which
// the reference start (rest at θ = π/4) passes near twice a period.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "mbobs/dynamics.hpp"
#include "mbobs/independent_constraints.hpp"
#include "mbobs/json_text.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/simulation.hpp"
#include "planar_model.hpp"
#include "support/mechanism_files.hpp"

namespace rodarray {

using Catch::Matchers::Contains;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using mbobs::models::planar::PlanarModel;

constexpr double kInertia = 3.0;    // kg m² about the pivots
constexpr double kGravityMoment = 35.0;  // J: V = 35 sin θ
constexpr int kTheta = 6;           // q = [x1, y1, x2, y2, x3, y3, θ]

nlohmann::json file() { return mbobs::readStrictJsonFile(mbobs_test::mechanismFile("rodarray1dof.json")); }
PlanarModel build(const nlohmann::json& j) { return PlanarModel(mbobs::models::planar::readMechanism(j, "rod.json")); }

std::string refusal(const nlohmann::json& j) {
  try {
    build(j);
  } catch (const mbobs::InputError& e) {
    return e.what();
  }
  return "";
}

// The closed-form configuration at angle θ: tip k at (2k + cos θ, sin θ).
VectorXd exactPosition(double theta) {
  VectorXd q(7);
  for (int k = 0; k < 3; ++k) q.segment(2 * k, 2) << 2.0 * k + std::cos(theta), std::sin(theta);
  q[kTheta] = theta;
  return q;
}

int rank(const MatrixXd& a) {
  Eigen::JacobiSVD<MatrixXd> svd(a);
  svd.setThreshold(1e-10);
  return static_cast<int>(svd.rank());
}

TEST_CASE("rodarray1dof: 7 constraints of rank 6 for one degree of freedom", "[rodarray]") {
  const auto model = build(file());
  REQUIRE(model.coordinateCount() == 7);
  REQUIRE(model.constraintCount() == 7);
  REQUIRE(model.dofCount() == 1);
  MatrixXd phiq(7, 7);
  model.constraintJacobian(exactPosition(0.3), phiq);
  CHECK(rank(phiq) == 6);
  const auto& dep = model.dependentIndices();
  MatrixXd phid(7, 6);
  for (int j = 0; j < 6; ++j) phid.col(j) = phiq.col(dep[static_cast<std::size_t>(j)]);
  CHECK(rank(phid) == 6);  // θ determines the rest: Φd has full column rank
}

TEST_CASE("rodarray1dof: least-squares position, velocity and acceleration problems", "[rodarray]") {
  const auto model = build(file());
  mbobs::Kinematics kinematics(model);
  // Near the flat configurations too (θ = ±0.05, π − 0.05), where the toolbox's x1 is singular.
  for (const double theta : {std::numbers::pi / 4, 0.05, -0.05, -std::numbers::pi / 2, 2.5, std::numbers::pi - 0.05}) {
    INFO("theta " << theta);
    const VectorXd exact = exactPosition(theta);
    VectorXd q = exact;
    q.head(6) += VectorXd::LinSpaced(6, 0.01, -0.008);  // a guess off the manifold
    const auto report = kinematics.solvePosition(q);
    CHECK(report.converged);
    CHECK(report.iterations <= 8);
    VectorXd phi(7);
    model.constraints(q, phi);
    CHECK(phi.lpNorm<Eigen::Infinity>() <= 1e-13);
    CHECK((q - exact).lpNorm<Eigen::Infinity>() <= 1e-13);

    // R: Φq R = 0 to round-off, R(θ) = 1, each tip moving along (−sin θ, cos θ).
    MatrixXd phiq(7, 7);
    model.constraintJacobian(q, phiq);
    const MatrixXd& R = kinematics.R();
    CHECK((phiq * R).lpNorm<Eigen::Infinity>() <= 4e-16 * phiq.lpNorm<Eigen::Infinity>());
    CHECK(R(kTheta, 0) == 1.0);
    for (int k = 0; k < 3; ++k) {
      CHECK(R(2 * k, 0) == Approx(-std::sin(theta)).margin(1e-15));
      CHECK(R(2 * k + 1, 0) == Approx(std::cos(theta)).margin(1e-15));
    }

    const double rate = 1.7, acceleration = -0.6;
    VectorXd qp(7), qpp(7);
    kinematics.solveVelocity(VectorXd::Constant(1, rate), qp);
    kinematics.solveAcceleration(qp, VectorXd::Constant(1, acceleration), qpp);
    VectorXd term(7);
    model.constraintJacobianDotTimesVelocity(q, qp, term);
    CHECK((phiq * qp).lpNorm<Eigen::Infinity>() <= 1e-14);
    CHECK((phiq * qpp + term).lpNorm<Eigen::Infinity>() <= 1e-13);
    const double s = std::sin(theta), c = std::cos(theta);
    for (int k = 0; k < 3; ++k) {
      CHECK(qp[2 * k] == Approx(-s * rate).margin(1e-14));
      CHECK(qp[2 * k + 1] == Approx(c * rate).margin(1e-14));
      CHECK(qpp[2 * k] == Approx(-c * rate * rate - s * acceleration).margin(1e-13));
      CHECK(qpp[2 * k + 1] == Approx(-s * rate * rate + c * acceleration).margin(1e-13));
    }

    // S on a consistent right-hand side c = Φq v: Φq S c = c; Sᵀ w solves Φdᵀ y = w with the
    // least-norm y, which lies in Φd's range (orthogonal to Φq's left null space).
    const VectorXd v = VectorXd::LinSpaced(7, -1.0, 2.0);
    const VectorXd consistent = phiq * v;
    VectorXd Sc(7);
    kinematics.applyS(consistent, Sc);
    CHECK(Sc[kTheta] == 0.0);
    CHECK((phiq * Sc - consistent).lpNorm<Eigen::Infinity>() <= 1e-13);
    const VectorXd w = VectorXd::LinSpaced(7, 0.5, -1.5);
    VectorXd y(7);
    kinematics.applySTranspose(w, y);
    const auto& dep = model.dependentIndices();
    for (std::size_t j = 0; j < dep.size(); ++j)
      CHECK(phiq.col(dep[j]).dot(y) == Approx(w[dep[j]]).margin(1e-13));
    Eigen::JacobiSVD<MatrixXd> svd(phiq, Eigen::ComputeFullU);
    CHECK(std::abs(svd.matrixU().col(6).dot(y)) <= 1e-12);
  }
  // At the flat configurations themselves Φd has column rank 5: refused as singular.
  for (const double theta : {0.0, std::numbers::pi}) {
    INFO("theta " << theta);
    CHECK_THROWS_WITH(kinematics.setConfiguration(exactPosition(theta)),
                      Contains("the dependent block of the constraint Jacobian is singular"));
  }
}

TEST_CASE("rodarray1dof: what does not take redundant constraints refuses them", "[rodarray]") {
  const auto model = build(file());
  mbobs::PositionSolverOptions sparse;
  sparse.linearSolver = mbobs::LinearSolverChoice::sparse;
  CHECK_THROWS_WITH(mbobs::Kinematics(model, sparse),
                    Contains("1 redundant constraint(s): the kinematics solve them on the dense path only"));
  CHECK_THROWS_WITH(mbobs::makeLagrangeBaumgarte(model),
                    Contains("1 redundant constraint(s) make the Lagrange multipliers' system singular"));
  mbobs::ModelErrors errors;
  errors.kinds = {mbobs::ModelErrors::Kind::barLength};
  errors.scale = 1.0;
  CHECK_THROWS_WITH(model.withErrors(errors), Contains("the model error 'bar_length' cannot be applied to it"));
  errors.kinds = {mbobs::ModelErrors::Kind::mass, mbobs::ModelErrors::Kind::gravity};
  CHECK(model.withErrors(errors)->parameters()["gravity_m_s2"] == -9.0);

  auto j = file();
  j.erase("redundant_constraints");
  CHECK_THAT(refusal(j), Contains("rod.json: mechanism 'rodarray1dof': /redundant_constraints: 1 redundant "
                                  "constraint(s) at the initial guess (rank of Phi_q 6, 7 constraints), 0 declared"));
  j["redundant_constraints"] = -1;
  CHECK_THAT(refusal(j), Contains("rod.json: /redundant_constraints: expected a count of redundant constraints"));
  j = nlohmann::json::parse(mbobs::readStrictJsonFile(mbobs_test::mechanismFile("fourbar.json")).dump());
  j["redundant_constraints"] = 1;
  CHECK_THAT(refusal(j), Contains("0 redundant constraint(s) at the initial guess (rank of Phi_q 4, 4 constraints), 1 declared"));
}

TEST_CASE("rodarray1dof: the view through independent constraint rows", "[rodarray]") {
  const auto model = build(file());
  const VectorXd q = exactPosition(0.7);
  const auto view = mbobs::withoutRedundantConstraints(model, q);
  REQUIRE(view);
  REQUIRE(view->constraintCount() == 6);
  CHECK(view->coordinateCount() == 7);
  CHECK(view->independentIndices() == model.independentIndices());
  MatrixXd full(7, 7), kept(6, 7), fullDot(7, 7), keptDot(6, 7);
  VectorXd phi(7), phiKept(6);
  const VectorXd v = VectorXd::LinSpaced(7, 0.3, -0.2);
  const VectorXd off = q + VectorXd::Constant(7, 1e-3);  // rows compared off the manifold too
  model.constraintJacobian(off, full);
  view->constraintJacobian(off, kept);
  model.constraintJacobianDot(off, v, fullDot);
  view->constraintJacobianDot(off, v, keptDot);
  model.constraints(off, phi);
  view->constraints(off, phiKept);
  CHECK(rank(kept) == 6);
  // Every kept row is one of the model's rows, in the model's order.
  Eigen::Index next = 0;
  for (Eigen::Index r = 0; r < 6; ++r) {
    while (next < 7 && !(full.row(next) == kept.row(r))) ++next;
    REQUIRE(next < 7);
    CHECK(phi[next] == phiKept[r]);
    CHECK(fullDot.row(next) == keptDot.row(r));
    ++next;
  }
  // The same manifold: the kinematics on the view give the model's R.
  mbobs::Kinematics onModel(model), onView(*view);
  onModel.setConfiguration(q);
  onView.setConfiguration(q);
  CHECK((onModel.R() - onView.R()).lpNorm<Eigen::Infinity>() <= 1e-15);
  // No view for a model without redundant constraints; a flat configuration is refused.
  const auto fourbar = PlanarModel(mbobs::models::planar::readMechanismFile(mbobs_test::mechanismFile("fourbar.json")));
  CHECK_FALSE(mbobs::withoutRedundantConstraints(fourbar, fourbar.initialPositionGuess()));
  std::unique_ptr<mbobs::Model> kept2;
  CHECK(&mbobs::independentConstraintsOf(fourbar, fourbar.initialPositionGuess(), kept2) == &fourbar);
  CHECK_THROWS_WITH(mbobs::withoutRedundantConstraints(model, exactPosition(0.0)),
                    Contains("the constraint Jacobian has rank 5 at the configuration given, expected 6"));
}

// Zero crossings of θ − θ₀ going up, linearly interpolated (s).
std::vector<double> upwardCrossings(const mbobs::Trajectory& tr, double theta0) {
  std::vector<double> out;
  for (std::size_t i = 1; i < tr.size(); ++i) {
    const double a = tr.q(static_cast<Eigen::Index>(i - 1), kTheta) - theta0;
    const double b = tr.q(static_cast<Eigen::Index>(i), kTheta) - theta0;
    if (a < 0.0 && b >= 0.0) out.push_back(tr.t[i - 1] + (tr.t[i] - tr.t[i - 1]) * a / (a - b));
  }
  return out;
}

double meanPeriod(const std::vector<double>& crossings) {
  REQUIRE(crossings.size() >= 3);
  return (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

TEST_CASE("rodarray1dof: ALI3-P and matrix R move as the exact pendulum and conserve energy", "[rodarray]") {
  const auto model = build(file());
  mbobs::Kinematics kinematics(model);
  const auto initial = mbobs::initialState(model, kinematics);
  CHECK(initial.qpp[kTheta] == Approx(-kGravityMoment * std::cos(std::numbers::pi / 4) / kInertia).epsilon(1e-12));
  const double omega = std::sqrt(kGravityMoment / kInertia);
  // From rest at θ = π/4 the swing about the hanging θ = −π/2 has amplitude 3π/4, period
  // 2π / (ω · AGM(1, cos(3π/8))) (the complete elliptic integral by the arithmetic-geometric mean).
  double a = 1.0, b = std::cos(3.0 * std::numbers::pi / 8.0);
  for (int i = 0; i < 10; ++i) {
    const double mean = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = mean;
  }
  const double period = 2.0 * std::numbers::pi / (omega * a);
  for (const std::string formulation : {"ali3p", "matrixr"}) {
    INFO(formulation);
    auto stepper = mbobs::makeFormulation(model, formulation);
    const auto tr = mbobs::simulate(model, *stepper, initial, 10.0, 1e-3);
    CHECK(tr.nonConvergedSteps == 0);
    // Measured 2e-13 / 6e-8 / 3e-5 (ALI3-P) and 1e-15 / 3e-15 / 4e-6 (matrix R): ALI3-P's
    // projections lose digits in the steps next to the flat configurations.
    CHECK(tr.maxPositionResidual() <= 1e-10);
    CHECK(tr.maxVelocityResidual() <= 3e-7);
    CHECK(tr.relativeEnergyDrift() <= 1e-4);
    // The coupler translates, and θ̇² = (2/J)(V(π/4) − V(θ)) along the whole run.
    double worstShape = 0.0, worstRate = 0.0;
    for (std::size_t i = 0; i < tr.size(); ++i) {
      const auto r = static_cast<Eigen::Index>(i);
      const double theta = tr.q(r, kTheta);
      worstShape = std::max(worstShape, (tr.q.row(r).head(6).transpose() - exactPosition(theta).head(6)).lpNorm<Eigen::Infinity>());
      const double exactRate2 = 2.0 / kInertia * kGravityMoment * (std::sin(std::numbers::pi / 4) - std::sin(theta));
      worstRate = std::max(worstRate, std::abs(tr.qp(r, kTheta) * tr.qp(r, kTheta) - exactRate2));
    }
    WARN(formulation << ": shape " << worstShape << ", rate² " << worstRate << ", drift " << tr.relativeEnergyDrift()
                     << ", period " << meanPeriod(upwardCrossings(tr, -std::numbers::pi / 2)) << " against " << period);
    CHECK(worstShape <= 3e-8);
    CHECK(worstRate <= 1e-3);
    CHECK(meanPeriod(upwardCrossings(tr, -std::numbers::pi / 2)) == Approx(period).epsilon(1e-4));
  }
}

TEST_CASE("rodarray1dof: small oscillations have the period 2π √(J / 35)", "[rodarray]") {
  auto j = file();
  const double theta0 = -std::numbers::pi / 2 + 0.01;
  j["coordinates"][0]["initial_rad"] = theta0;
  // The guesses on the hanging branch: the angle row pins only x1 there (|sin θ| > 0.7).
  for (int k = 0; k < 3; ++k) j["points"][3 + k]["guess_m"] = {2.0 * k + std::cos(theta0), std::sin(theta0)};
  const auto model = build(j);
  mbobs::Kinematics kinematics(model);
  const auto initial = mbobs::initialState(model, kinematics);
  auto stepper = mbobs::makeAli3p(model);
  const auto tr = mbobs::simulate(model, *stepper, initial, 8.0, 1e-3);
  const double period = 2.0 * std::numbers::pi * std::sqrt(kInertia / kGravityMoment);
  const double measured = meanPeriod(upwardCrossings(tr, -std::numbers::pi / 2));
  WARN("small-oscillation period " << measured << " s against " << period << " s");
  // Amplitude 0.01 rad lengthens it by a²/16 ≈ 6e-6; the trapezoidal rule at 1 ms by ≈ (ωΔt)²/12 ≈ 1e-6.
  CHECK(measured == Approx(period).epsilon(2e-5));
}

}  // namespace rodarray

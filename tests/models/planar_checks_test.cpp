// The planar model's refusals (each names the element, the file and the JSON path), its
// driving constraints, its sparse values and its parameters() round trip.
#include <catch2/catch.hpp>

#include <numbers>

#include <nlohmann/json.hpp>

#include "mbobs/json_text.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/simulation.hpp"
#include "planar_model.hpp"
#include "support/mechanism_files.hpp"

namespace planar_checks {

using Catch::Matchers::Contains;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using nlohmann::json;
using mbobs::models::planar::PlanarModel;

json fileJson(const std::string& name) { return mbobs::readStrictJsonFile(mbobs_test::mechanismFile(name)); }

PlanarModel build(const json& j) { return PlanarModel(mbobs::models::planar::readMechanism(j, "test.json")); }

// The message of the InputError that building `j` throws ("" if none).
std::string refusal(const json& j) {
  try {
    build(j);
  } catch (const mbobs::InputError& e) {
    return e.what();
  }
  return "";
}

// The test cases live in the namespace too: the area builds as unity batches, where a
// using-directive would reach the other sources of the batch.

TEST_CASE("planar: structural errors name the element, the file and the JSON path", "[planar]") {
  SECTION("body on coincident points") {
    json j = fileJson("pendulum.json");
    j["points"][1]["guess_m"] = {0, 0};
    j["bodies"][0].erase("length_m");  // geometry from the points' positions: A and 1 coincide
    CHECK_THAT(refusal(j), Contains("test.json: /bodies/0/points: body 'bar' is on coincident points 'A' and '1'"));
  }
  SECTION("a point named twice, a body on fixed points only, a slider on its own line") {
    json j = fileJson("fourbar.json");
    j["bodies"][1]["points"] = {"1", "1"};
    CHECK_THAT(refusal(j), Contains("test.json: /bodies/1/points/1: point '1' named twice"));
    j = fileJson("fourbar.json");
    j["bodies"].push_back({{"name", "ground"}, {"points", {"A", "B"}}});
    CHECK_THAT(refusal(j), Contains("/bodies/3/points: body 'ground' is on fixed points only"));
    j = fileJson("slider-crank.json");
    j["sliders"] = {{{"name", "s"}, {"point", "O"}, {"line", {"O", "G"}}}};
    CHECK_THAT(refusal(j), Contains("/sliders/0/point: slider 's': the sliding point 'O' is one of the line's points"));
  }
  SECTION("point on no body") {
    json j = fileJson("pendulum.json");
    j["points"].push_back({{"name", "loose"}, {"guess_m", {1, 1}}});
    CHECK_THAT(refusal(j), Contains("test.json: /points: point 'loose' is on no body"));
  }
  SECTION("unknown name, with the nearest") {
    json j = fileJson("fourbar.json");
    j["bodies"][1]["points"][1] = "22";
    CHECK_THAT(refusal(j), Contains("test.json: /bodies/1/points/1: unknown point '22'; points: A, 1, 2, B"));
    j = fileJson("fourbar.json");
    j["independent"] = {"thetta"};
    CHECK_THAT(refusal(j), Contains("/independent/0: unknown coordinate 'thetta'"));
    CHECK_THAT(refusal(j), Contains("did you mean 'theta'?"));
  }
  SECTION("duplicate name") {
    json j = fileJson("fourbar.json");
    j["bodies"][2]["name"] = "crank";
    CHECK_THAT(refusal(j), Contains("test.json: /bodies/2/name: duplicate body name 'crank'"));
    j = fileJson("fourbar.json");
    j["coordinates"][0]["name"] = "x1";  // the x of point 1
    CHECK_THAT(refusal(j), Contains("/coordinates/0/name: duplicate coordinate name 'x1'"));
  }
  SECTION("unknown key") {
    json j = fileJson("fourbar.json");
    j["bodies"][0]["mass"] = 2;
    CHECK_THAT(refusal(j), Contains("test.json: /bodies/0: unknown key 'mass'; did you mean 'mass_kg'?"));
  }
  SECTION("independent coordinates that do not match the mobility") {
    json j = fileJson("fourbar.json");
    j["independent"] = {"theta", "x2"};
    CHECK_THAT(refusal(j), Contains("/independent: 2 independent coordinates (theta, x2) but the mobility is 1"));
    j = fileJson("fivebar.json");
    j["independent"] = {"theta1"};
    CHECK_THAT(refusal(j), Contains("1 independent coordinate (theta1) but the mobility is 2"));
  }
  SECTION("a guess from which the position problem does not converge") {
    json j = fileJson("fourbar.json");
    j["bodies"][1]["length_m"] = 1;  // 2 + 1 + 5 < 10: the loop cannot close
    CHECK_THAT(refusal(j), Contains("test.json: mechanism 'fourbar': the position problem does not converge from the initial guess"));
  }
  SECTION("a mass matrix not positive definite on the constraint manifold") {
    json j = fileJson("pendulum.json");
    j["bodies"][0]["mass_kg"] = 0;
    CHECK_THAT(refusal(j), Contains("the mass matrix is not positive definite on the constraint manifold"));
    CHECK_THAT(refusal(j), Contains("independent coordinate 'theta'"));
  }
  SECTION("an angle on points of no common body") {
    json j = fileJson("fourbar.json");
    j["coordinates"][0]["points"] = {"A", "2"};
    CHECK_THAT(refusal(j), Contains("/coordinates/0/points: angle coordinate 'theta': points 'A' and '2' are not on one body"));
  }
  SECTION("damping errors on a mechanism without dampers") {
    const auto model = mbobs::models::planar::loadPlanarModel(mbobs_test::mechanismFile("fivebar.json"));
    mbobs::ModelErrors errors;
    errors.kinds = {mbobs::ModelErrors::Kind::dampingAdded};
    CHECK_THROWS_WITH(model->withErrors(errors), Contains("has no damping"));
  }
}

TEST_CASE("planar: a driving constraint makes its coordinate follow the table", "[planar]") {
  // The five-bar with its second crank driven: one degree of freedom left.
  json j = fileJson("fivebar.json");
  j["independent"] = {"theta1"};
  j["driving_constraints"] = {{{"name", "crank2 drive"}, {"coordinate", "theta2"},
                               {"time_s", {0.0, 1.0, 2.0}}, {"value_rad", {3.14159, 2.8, 3.3}}}};
  const PlanarModel model = build(j);
  REQUIRE(model.hasDrivingConstraints());
  REQUIRE(model.dofCount() == 1);
  mbobs::Kinematics kinematics(model);
  const auto initial = mbobs::initialState(model, kinematics);
  CHECK(initial.q[7] == Approx(3.14159).epsilon(1e-12));
  auto stepper = mbobs::makeAli3p(model);
  const auto trajectory = mbobs::simulate(model, *stepper, initial, 2.0, 5e-3);
  for (std::size_t i = 0; i < trajectory.size(); i += 50) {
    const double t = trajectory.t[i];
    const double expected = t <= 1.0 ? 3.14159 + (2.8 - 3.14159) * t : 2.8 + 0.5 * (t - 1.0);
    INFO("t = " << t);
    CHECK(trajectory.q(static_cast<Eigen::Index>(i), 7) == Approx(expected).margin(1e-9));
  }
  CHECK(trajectory.maxPositionResidual() < 1e-8);
  CHECK(trajectory.nonConvergedSteps == 0);
}

TEST_CASE("planar: sparse values equal the dense terms on every mechanism file", "[planar]") {
  for (const auto& path : mbobs_test::mechanismFiles()) {
    INFO("mechanism file " << path);
    const auto model = mbobs::models::planar::loadPlanarModel(path);
    const int n = model->coordinateCount(), m = model->constraintCount();
    mbobs::Kinematics kinematics(*model);
    const auto s = mbobs::initialState(*model, kinematics);
    const VectorXd v = VectorXd::LinSpaced(n, -1.0, 2.0);
    auto onPattern = [](const mbobs::SparsityPattern& p, const MatrixXd& dense) {
      VectorXd out(static_cast<Eigen::Index>(p.size()));
      for (std::size_t k = 0; k < p.size(); ++k) out[static_cast<Eigen::Index>(k)] = dense(p.row[k], p.col[k]);
      return out;
    };
    auto coverage = [](const mbobs::SparsityPattern& p, MatrixXd dense) {
      for (std::size_t k = 0; k < p.size(); ++k) dense(p.row[k], p.col[k]) = 0.0;
      return dense.cwiseAbs().maxCoeff();  // what the pattern misses
    };
    MatrixXd J(m, n), Jd(m, n), M(n, n), K(n, n), C(n, n);
    model->constraintJacobian(s.q, J);
    model->constraintJacobianDot(s.q, v, Jd);
    model->massMatrix(s.q, M);
    model->forceJacobians(s.q, v, 0.5, K, C);
    const auto jp = model->constraintJacobianPattern(), mp = model->massMatrixPattern(),
               fp = model->forceJacobianPattern();
    CHECK(coverage(jp, J) == 0.0);
    CHECK(coverage(jp, Jd) == 0.0);
    CHECK(coverage(mp, M) == 0.0);
    CHECK(coverage(fp, K) == 0.0);
    CHECK(coverage(fp, C) == 0.0);
    VectorXd values(static_cast<Eigen::Index>(jp.size()));
    model->constraintJacobianValues(s.q, values);
    CHECK(values == onPattern(jp, J));
    model->constraintJacobianDotValues(s.q, v, values);
    CHECK(values == onPattern(jp, Jd));
    VectorXd massValues(static_cast<Eigen::Index>(mp.size()));
    model->massMatrixValues(s.q, massValues);
    CHECK(massValues == onPattern(mp, M));
    VectorXd kValues(static_cast<Eigen::Index>(fp.size())), cValues(kValues.size());
    model->forceJacobianValues(s.q, v, 0.5, kValues, cValues);
    CHECK(kValues == onPattern(fp, K));
    CHECK(cValues == onPattern(fp, C));
  }
}

TEST_CASE("planar: parameters() is a mechanism file that builds the same model", "[planar]") {
  for (const auto& path : mbobs_test::mechanismFiles()) {
    INFO("mechanism file " << path);
    const auto model = mbobs::models::planar::loadPlanarModel(path);
    json j = model->parameters();
    CHECK(j.at("mechanism") == path);
    j.erase("mechanism");
    const PlanarModel copy = build(j);
    CHECK(copy.name() == model->name());
    CHECK(copy.coordinateNames() == model->coordinateNames());
    const int n = model->coordinateCount(), m = model->constraintCount();
    mbobs::Kinematics kinematics(*model);
    const auto s = mbobs::initialState(*model, kinematics);
    MatrixXd a(m, n), b(m, n), Ma(n, n), Mb(n, n);
    model->constraintJacobian(s.q, a);
    copy.constraintJacobian(s.q, b);
    CHECK((a - b).cwiseAbs().maxCoeff() <= 1e-14 * std::max(1.0, a.cwiseAbs().maxCoeff()));
    model->massMatrix(s.q, Ma);
    copy.massMatrix(s.q, Mb);
    CHECK((Ma - Mb).cwiseAbs().maxCoeff() <= 1e-14 * std::max(1.0, Ma.cwiseAbs().maxCoeff()));
    VectorXd Qa(n), Qb(n);
    model->forces(s.q, s.qp, 3.0, Qa);
    copy.forces(s.q, s.qp, 3.0, Qb);
    CHECK((Qa - Qb).cwiseAbs().maxCoeff() <= 1e-14 * std::max(1.0, Qa.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("planar: every model error applies to every mechanism file, on the elements it names", "[planar]") {
  using Kind = mbobs::ModelErrors::Kind;
  for (const auto& path : mbobs_test::mechanismFiles()) {
    INFO("mechanism file " << path);
    const auto model = mbobs::models::planar::loadPlanarModel(path);
    const json nominal = model->parameters();
    const auto& m = model->mechanism();
    for (const std::string& kind : mbobs::ModelErrors::names()) {
      INFO("model error " << kind);
      mbobs::ModelErrors errors;
      errors.kinds = {mbobs::ModelErrors::parse(kind)};
      errors.scale = 2.0;
      const bool damped = !m.springs.empty() || !m.coordinateSprings.empty();
      if (!damped && (errors.has(Kind::dampingAdded) || errors.has(Kind::dampingRemoved))) {
        CHECK_THROWS_WITH(model->withErrors(errors), Contains("has no damping"));
        continue;
      }
      if (m.redundantConstraints > 0 && errors.has(Kind::barLength)) {
        CHECK_THROWS_WITH(model->withErrors(errors), Contains("has redundant constraints"));
        continue;
      }
      const auto changed = model->withErrors(errors);  // assembled and checked again
      const json after = changed->parameters();
      if (errors.has(Kind::dampingAdded))
        for (std::size_t k = 0; k < m.coordinateSprings.size(); ++k) {
          const auto key = nominal["forces"]["coordinate_springs"][k].contains("damping_N_m_s_rad") ? "damping_N_m_s_rad" : "damping_N_s_m";
          CHECK(after["forces"]["coordinate_springs"][k][key].get<double>() ==
                Approx(nominal["forces"]["coordinate_springs"][k][key].get<double>() + 20.0));
        }
      if (errors.has(Kind::constantTorque))
        for (const auto& t : changed->parameters()["forces"].value("torques", json::array()))
          if (!t.contains("time_s")) CHECK(t.value("torque_N_m", t.value("force_N", 1.0)) == 0.0);
      if (errors.has(Kind::gravity)) CHECK(after["gravity_m_s2"] == nominal["gravity_m_s2"].get<double>() + 2.0);
      if (errors.has(Kind::mass)) {
        const std::size_t b = static_cast<std::size_t>(m.massBody);
        CHECK(after["bodies"][b]["mass_kg"].get<double>() == Approx(1.2 * nominal["bodies"][b]["mass_kg"].get<double>()));
      }
      if (errors.has(Kind::barLength)) {
        const std::size_t b = static_cast<std::size_t>(m.barLengthBody);
        CHECK(after["bodies"][b]["geometry_m"][1][0].get<double>() ==
              Approx(1.02 * nominal["bodies"][b]["geometry_m"][1][0].get<double>()));
      }
      if (errors.has(Kind::initialPosition) || errors.has(Kind::initialVelocity)) {
        const VectorXd delta = errors.has(Kind::initialPosition)
                                   ? VectorXd(changed->initialPositionGuess() - model->initialPositionGuess())
                                   : VectorXd(changed->initialIndependentVelocity() - model->initialIndependentVelocity());
        const double expected = errors.has(Kind::initialPosition) ? 2.0 * std::numbers::pi / 16.0 : 20.0;
        for (int i = 0; i < model->dofCount(); ++i) {
          const int q = errors.has(Kind::initialPosition) ? model->independentIndices()[static_cast<std::size_t>(i)] : i;
          CHECK(delta[q] == Approx(expected));
        }
      }
    }
  }
}

TEST_CASE("planar: at rest and without torques the forces are minus the gradient of the potential", "[planar]") {
  // Checks the signs of gravity and of the springs (the Jacobian tests check K and C against Q).
  for (const auto& path : mbobs_test::mechanismFiles()) {
    INFO("mechanism file " << path);
    json j = mbobs::readStrictJsonFile(path);
    if (j.contains("forces")) j["forces"].erase("torques");
    const PlanarModel model = build(j);
    const int n = model.coordinateCount();
    mbobs::Kinematics kinematics(model);
    const VectorXd q = mbobs::initialState(model, kinematics).q;
    VectorXd Q(n), gradient(n);
    model.forces(q, VectorXd::Zero(n), 0.0, Q);
    for (int k = 0; k < n; ++k) {
      VectorXd plus = q, minus = q;
      plus[k] += 1e-6;
      minus[k] -= 1e-6;
      gradient[k] = (model.potentialEnergy(plus) - model.potentialEnergy(minus)) / 2e-6;
    }
    CHECK((Q + gradient).cwiseAbs().maxCoeff() <= 1e-6 * std::max(1.0, Q.cwiseAbs().maxCoeff()));
  }
}

}  // namespace planar_checks

// The toolbox's errorEKF family beside errorEKF and errorEKF_FE: errorEKF_EJ and its direct twin
// Direct_eEKF_FJ, Direct_eEKF_FE, AerrorEKF and errorEKF_shaping.
#include <array>
#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "error_ekf_family.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/error.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/simulation.hpp"
#include "protocol.hpp"

namespace {
using mbobs::filters::ErrorEkf;
using mbobs::filters::ErrorEkfFe;

double largestDifference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  REQUIRE(a.rows() == b.rows());
  return (a - b).cwiseAbs().maxCoeff();
}

// z̈ of the matrix-R dynamics at the DOFs (z, ż), from q near them (the same assembly branch).
Eigen::VectorXd familyAccelerations(const mbobs::Model& model, const Eigen::VectorXd& qNear, const Eigen::VectorXd& z,
                                    const Eigen::VectorXd& zp, double t) {
  mbobs::Kinematics kinematics(model);
  Eigen::VectorXd q = qNear;
  q(model.independentIndices()) = z;
  REQUIRE(kinematics.solvePosition(q).converged);
  Eigen::VectorXd qp(model.coordinateCount()), qpp(model.coordinateCount());
  kinematics.solveVelocity(zp, qp);
  mbobs::makeMatrixR(model)->accelerations(q, qp, t, qpp);
  return qpp(model.independentIndices());
}
}  // namespace

TEST_CASE("errorEKF_EJ's transition is the Taylor step of the exact dz''/d(z, z') at the previous estimate",
          "[filters][errorEKF_EJ]") {
  for (const std::string model : {"fourbar", "fivebar"}) {
    INFO(model);
    testing::Protocol protocol(model, model == "fourbar" ? testing::kCouplerGyro : testing::kCrankEncoders, 4, 0.5);
    // The position-problem correction keeps the estimate on the manifold, where the finite
    // differences are taken (the first-order one leaves it O(δz²) off).
    ErrorEkf filter(mbobs::filters::errorEkfEj());
    auto setup = protocol.setup;
    setup.parameters = {{"correction", "position_problem"}};
    filter.initialize(setup);
    for (std::size_t i = 0; i < 40; ++i) filter.step(protocol.measurements[i]);
    const mbobs::State before = filter.estimate();
    filter.step(protocol.measurements[40]);
    const auto& m = *protocol.filterModel;
    const int f = m.dofCount();
    const Eigen::VectorXd z = before.q(m.independentIndices()), zp = before.qp(m.independentIndices());
    const double h = 1e-6, dt = protocol.setup.dt;
    Eigen::MatrixXd Az(f, f), Azp(f, f);
    for (int k = 0; k < f; ++k) {
      const Eigen::VectorXd e = Eigen::VectorXd::Unit(f, k) * h;
      Az.col(k) = (familyAccelerations(m, before.q, z + e, zp, before.t) -
                   familyAccelerations(m, before.q, z - e, zp, before.t)) / (2 * h);
      Azp.col(k) = (familyAccelerations(m, before.q, z, zp + e, before.t) -
                    familyAccelerations(m, before.q, z, zp - e, before.t)) / (2 * h);
    }
    Eigen::MatrixXd expected = Eigen::MatrixXd::Identity(2 * f, 2 * f);
    expected.topRightCorner(f, f).diagonal().setConstant(dt);
    expected.topLeftCorner(f, f) += 0.5 * dt * dt * Az;
    expected.topRightCorner(f, f) += 0.5 * dt * dt * Azp;
    expected.bottomLeftCorner(f, f) += dt * Az;
    expected.bottomRightCorner(f, f) += dt * Azp;
    INFO("A_z " << Az << " A_zp " << Azp << "\nF " << filter.transition());
    CHECK(largestDifference(filter.transition(), expected) < 1e-8);
    CHECK(largestDifference(filter.transition(), Eigen::MatrixXd::Identity(2 * f, 2 * f)) > 1e-4);
  }
}

TEST_CASE("the direct twins agree with their error-state filters to round-off", "[filters][Direct_eEKF_FJ]") {
  for (const auto& [model, sensors] : {std::pair{std::string("fourbar"), testing::kCouplerGyro},
                                       std::pair{std::string("fivebar"), testing::kCrankEncoders}}) {
    INFO(model);
    testing::Protocol protocol(model, sensors, 7);
    const auto ej = protocol.run([] { return std::make_unique<ErrorEkf>(mbobs::filters::errorEkfEj()); }, {}, true);
    const auto fj = protocol.run([] { return std::make_unique<ErrorEkf>(mbobs::filters::directEekfFj()); }, {}, true);
    REQUIRE_FALSE(ej.diverged);
    const double fjDifference = largestDifference(ej.q, fj.q);
    // The same noise for both FE filters (the five-bar demo gives Direct_eEKF_FE another).
    const nlohmann::json noise = {{"transition_noise_zpp", model == "fourbar" ? 0.0022907446432425577 : 0.10995574287564276}};
    const auto fe = protocol.run([] { return std::make_unique<ErrorEkfFe>(); }, noise, true);
    const auto dfe = protocol.run([] { return mbobs::filters::makeDirectEekfFe(); }, noise, true);
    REQUIRE_FALSE(fe.diverged);
    const double feDifference = largestDifference(fe.q, dfe.q);
    WARN(model << ": largest |q| difference errorEKF_EJ - Direct_eEKF_FJ " << fjDifference
               << ", errorEKF_FE - Direct_eEKF_FE " << feDifference);
    CHECK(fjDifference < 1e-9);
    CHECK(feDifference < 1e-9);
    CHECK(largestDifference(ej.qp, fj.qp) < 1e-8);
    CHECK(largestDifference(fe.qp, dfe.qp) < 1e-8);
  }
}

TEST_CASE("each of the errorEKF family tracks on the four-bar coupler gyro and the five-bar crank encoders, 5 seeds",
          "[filters][errorEKF_family]") {
  for (const auto& member : testing::errorEkfFamily())
    for (const auto& [model, sensors] : {std::pair{std::string("fourbar"), testing::kCouplerGyro},
                                         std::pair{std::string("fivebar"), testing::kCrankEncoders}}) {
      double mean[3] = {0, 0, 0};
      const bool fourbar = model == "fourbar";
      for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        testing::Protocol protocol(model, sensors, seed);
        const auto r = protocol.run(member.make, fourbar ? member.fourbarParameters : nlohmann::json::object());
        INFO(testing::describe(member.name + " " + model + " seed " + std::to_string(seed), r));
        CHECK(testing::tracks(r));
        mean[0] += r.filter.meanPosition() / 5;
        mean[1] += r.filter.meanVelocity() / 5;
        mean[2] += r.filter.meanAcceleration() / 5;
      }
      WARN(member.name << " " << model << ", seeds 1..5: mean RMSE z " << mean[0] << " zp " << mean[1] << " zpp "
                       << mean[2]);
      if (!fourbar) continue;  // the toolbox's figures are of the four-bar coupler gyro
      for (int k = 0; k < 3; ++k) {
        INFO(member.name << " quantity " << k << ": " << mean[k] << " against " << member.magnitude[k]);
        CHECK(testing::withinFactor2(mean[k], member.magnitude[k]));
      }
    }
}

namespace {
// A run whose plant noise is AerrorEKF's model: the filter's own model (no model errors) as
// truth, driven by a generalized force at the DOF that is a random walk with increments M̄(q)·ξ,
// ξ of per-step variance `q`, as the filter accumulates its force corrections M̄·δz̈: each
// increment moves the truth's z̈ by ξ (matrix R: z̈ = M̄⁻¹(Q̄ + Qm)) at the step it is drawn.
struct KnownNoiseRun {
  std::unique_ptr<mbobs::Model> model;
  mbobs::SensorSet sensors;
  mbobs::GroundTruth groundTruth;
  std::vector<mbobs::Measurement> measurements;
  mbobs::FilterSetup setup;
};

KnownNoiseRun knownNoiseRun(double q, double duration, std::uint64_t seed) {
  KnownNoiseRun run;
  run.model = testing::makeModel("fourbar");
  const auto& m = *run.model;
  const std::vector<testing::SensorRequest> requests{{"encoder", {{"attach", "crank"}}},
                                                     {"gyroscope", {{"attach", "coupler"}}}};
  for (const auto& r : requests) run.sensors.add(testing::makeSensor(r, m));
  const double dt = 5e-3;
  run.groundTruth = mbobs::simulateGroundTruth(m, m, duration, dt);
  auto& truth = run.groundTruth.truth;
  auto stepper = mbobs::makeGroundTruthStepper(m, "matrixr");
  stepper->reset();
  mbobs::Kinematics kinematics(m);
  const int n = m.coordinateCount(), j = m.independentIndices()[0];
  Eigen::MatrixXd M(n, n);
  mbobs::State s;
  s.q = truth.q.row(0).transpose();
  s.qp = truth.qp.row(0).transpose();
  s.qpp = truth.qpp.row(0).transpose();
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal(0.0, std::sqrt(q));
  stepper->extraForce().setZero();
  for (std::size_t i = 1; i < truth.size(); ++i) {
    stepper->step(s, dt);
    truth.q.row(static_cast<Eigen::Index>(i)) = s.q.transpose();
    truth.qp.row(static_cast<Eigen::Index>(i)) = s.qp.transpose();
    truth.qpp.row(static_cast<Eigen::Index>(i)) = s.qpp.transpose();
    kinematics.setConfiguration(s.q);
    m.massMatrix(s.q, M);
    stepper->extraForce()[j] += (kinematics.R().transpose() * M * kinematics.R())(0, 0) * normal(random);
  }
  run.measurements = mbobs::synthesizeMeasurements(run.sensors, run.groundTruth, seed + 1);
  run.setup = mbobs::makeFilterSetup(m, run.sensors, Eigen::VectorXd::Ones(run.sensors.dimension()), dt,
                                     nlohmann::json::object());
  return run;
}

// AerrorEKF's adapted δz̈ noise, averaged over the second half of the run.
double adaptedNoise(const KnownNoiseRun& run, const nlohmann::json& parameters) {
  auto filter = mbobs::filters::makeAerrorEkf();
  auto setup = run.setup;
  setup.parameters = parameters;
  filter->initialize(setup);
  const auto& noise = dynamic_cast<const mbobs::filters::AdaptivePlantNoise&>(filter->plantNoise());
  double sum = 0.0;
  std::size_t counted = 0;
  for (std::size_t i = 0; i < run.measurements.size(); ++i) {
    filter->step(run.measurements[i]);
    if (2 * i >= run.measurements.size()) {
      sum += noise.accelerationNoise()[0];
      ++counted;
    }
  }
  return sum / static_cast<double>(counted);
}
}  // namespace

TEST_CASE("AerrorEKF's adapted plant noise converges towards the true one", "[filters][AerrorEKF]") {
  const double q = 2.5e-3;  // per-step variance of the truth's acceleration random walk (rad²/s⁴)
  const auto run = knownNoiseRun(q, 10.0, 21);
  for (const char* form : {"textbook", "reference"})
    for (const double start : {q * 100.0, q / 100.0}) {
      const double adapted =
          adaptedNoise(run, {{"transition_noise_zpp", start}, {"adaptation_form", form}});
      WARN("AerrorEKF (" << form << ") from " << start << ": adapted " << adapted << " against the true "
                         << q);
      CHECK(testing::withinFactor2(adapted, q));
    }
}

TEST_CASE("the errorEKF family reruns bit for bit for a seed", "[filters][errorEKF_family]") {
  for (const auto& member : testing::errorEkfFamily()) {
    INFO(member.name);
    testing::Protocol first("fivebar", testing::kCrankEncoders, 3, 2.0);
    testing::Protocol second("fivebar", testing::kCrankEncoders, 3, 2.0);
    const auto a = first.run(member.make, nlohmann::json::object(), true);
    const auto b = second.run(member.make, nlohmann::json::object(), true);
    CHECK(testing::sameHistory(a, b));
    const auto rows = a.positionStd.rows() - 1;  // row 0 has no covariance: NaN in both
    CHECK((a.positionStd.bottomRows(rows).array() == b.positionStd.bottomRows(rows).array()).all());
  }
}

TEST_CASE("the errorEKF family's options: fixed keys, their own keys and the tuning table's", "[filters][errorEKF_family]") {
  testing::Protocol fourbar("fourbar", testing::kCouplerGyro, 10, 0.5);
  testing::Protocol fivebar("fivebar", testing::kCrankEncoders, 10, 0.5);
  const auto ej = [] { return std::make_unique<ErrorEkf>(mbobs::filters::errorEkfEj()); };
  CHECK_THROWS_WITH(fourbar.run(ej, {{"transition", "kinematic"}}),
                    Catch::Contains("errorEKF_EJ is errorEKF with \"transition\": \"exact\"; expected that or nothing, "
                                    "got \"kinematic\""));
  CHECK_NOTHROW(fourbar.run(ej, {{"transition", "exact"}}));
  // errorEKF with "transition": "exact" is errorEKF_EJ, bit for bit.
  CHECK(testing::sameHistory(fourbar.run(ej, {}, true),
                             fourbar.run([] { return std::make_unique<ErrorEkf>(); }, {{"transition", "exact"}}, true)));
  CHECK_THROWS_WITH(fivebar.run([] { return std::make_unique<ErrorEkf>(); },
                                {{"transition", "exact"}, {"excluded_dofs", {"theta2"}}}),
                    Catch::Contains("expected none with \"transition\": \"exact\""));
  CHECK_THROWS_WITH(fourbar.run([] { return mbobs::filters::makeAerrorEkf(); }, {{"adaptation_window", 0}}),
                    Catch::Contains("adaptation_window: expected an integer ≥ 1, got 0"));
  CHECK_THROWS_WITH(fourbar.run([] { return mbobs::filters::makeAerrorEkf(); }, {{"adaptation_form", "next"}}),
                    Catch::Contains("expected \"textbook\" or \"reference\", got \"next\""));
  CHECK_THROWS_WITH(fourbar.run([] { return mbobs::filters::makeErrorEkfShaping(); }, {{"shaping_noise_zpp", {{"phi", 1.0}}}}),
                    Catch::Contains("'phi' is not a DOF of model"));
  CHECK_THROWS_AS(fourbar.run([] { return mbobs::filters::makeDirectEekfFe(); }, {{"adaptation_window", 5}}),
                  mbobs::InputError);
  // The demo's W_σ per mechanism come from the tuning table's "options".
  auto shaping = mbobs::filters::makeErrorEkfShaping();
  shaping->initialize(fivebar.setup);
  const auto resolved = shaping->resolvedParameters();
  CHECK(resolved.at("shaping_noise_zpp").at("theta1").get<double>() == 7.1105e-04);
  CHECK(resolved.at("shaping_noise_zpp").at("theta2").get<double>() == 2.1196e-04);
  CHECK(resolved.at("noise_state_layout") == "by_dof");
  CHECK(shaping->covariance().rows() == 12);
  CHECK(shaping->layout().acceleration == std::vector<int>{4, 5});
}

TEST_CASE("errorEKF_shaping's reference noise-state layout differs from the corrected one only for f > 1",
          "[filters][errorEKF_shaping]") {
  const auto shaping = [] { return mbobs::filters::makeErrorEkfShaping(); };
  testing::Protocol fourbar("fourbar", testing::kCouplerGyro, 5, 3.0);
  CHECK(testing::sameHistory(fourbar.run(shaping, {}, true), fourbar.run(shaping, {{"noise_state_layout", "reference"}}, true)));
  testing::Protocol fivebar("fivebar", testing::kCrankEncoders, 5, 3.0);
  const auto corrected = fivebar.run(shaping, {}, true);
  const auto reference = fivebar.run(shaping, {{"noise_state_layout", "reference"}}, true);
  CHECK_FALSE(testing::sameHistory(corrected, reference));
  CHECK(testing::tracks(reference));
  // The weights adapt: W1 leaves 0 on a run with readings.
  auto filter = mbobs::filters::makeErrorEkfShaping();
  filter->initialize(fivebar.setup);
  for (const auto& m : fivebar.measurements) filter->step(m);
  const auto& noise = dynamic_cast<const mbobs::filters::ShapedPlantNoise&>(filter->plantNoise());
  WARN("errorEKF_shaping five-bar, 3 s: W1 " << noise.weights().transpose());
  CHECK(noise.weights().maxCoeff() > 0.0);
  CHECK(noise.weights().maxCoeff() <= 1.0);
}

TEST_CASE("AerrorEKF's two adaptation forms agree with a reading at every step and differ between sparse readings",
          "[filters][AerrorEKF]") {
  const auto aerror = [] { return mbobs::filters::makeAerrorEkf(); };
  const nlohmann::json reference = {{"adaptation_form", "reference"}};
  testing::Protocol everyStep("fourbar", testing::kCouplerGyro, 6, 3.0);
  // F's δz̈ rows are [0 0 I]: the δz̈ diagonal of F P Fᵀ is P's, whichever F, and k = 1.
  CHECK(testing::sameHistory(everyStep.run(aerror, {}, true), everyStep.run(aerror, reference, true)));
  testing::Protocol sparse("fourbar", testing::kCouplerGyro, 6, 3.0);
  for (std::size_t i = 0; i < sparse.measurements.size(); ++i)
    if ((i + 1) % 4 != 0) sparse.measurements[i].available.setConstant(false);
  const auto textbook = sparse.run(aerror, {}, true), toolbox = sparse.run(aerror, reference, true);
  INFO(testing::describe("AerrorEKF, a reading every 4th step, textbook", textbook));
  INFO(testing::describe("AerrorEKF, a reading every 4th step, reference", toolbox));
  CHECK_FALSE(testing::sameHistory(textbook, toolbox));
  CHECK(testing::tracks(textbook));
  CHECK(testing::tracks(toolbox));
}

TEST_CASE("AerrorEKF's textbook form finds the true plant noise between sparse readings too", "[filters][AerrorEKF]") {
  const double q = 2.5e-3;
  auto run = knownNoiseRun(q, 10.0, 21);
  for (std::size_t i = 0; i < run.measurements.size(); ++i)
    if ((i + 1) % 4 != 0) run.measurements[i].available.setConstant(false);
  const double textbook = adaptedNoise(run, {{"transition_noise_zpp", q * 100.0}});
  const double reference = adaptedNoise(run, {{"transition_noise_zpp", q * 100.0}, {"adaptation_form", "reference"}});
  WARN("AerrorEKF, a reading every 4th step: adapted " << textbook << " (textbook), " << reference
                                                       << " (reference) against the true " << q);
  CHECK(testing::withinFactor2(textbook, q));
}

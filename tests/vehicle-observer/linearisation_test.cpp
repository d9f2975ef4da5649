// errorEKF's options built on the linearised dynamics, on the vehicle: the "dynamic" transition
// against finite differences of one ALI3-P step of the filter's model (the map the error
// actually goes through), and the quasi-static response of the excluded DOFs against the tyre
// loads it is meant to keep. What they buy on the drive is in observer_test.cpp.
#include <cmath>

#include <catch2/catch.hpp>

#include "dof_names.hpp"
#include "error_ekf.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/estimation.hpp"
#include "mbobs/index_ops.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/runner/experiment.hpp"
#include "mbobs/runner/grid.hpp"
#include "mbobs/runner/instantiate.hpp"
#include "mbobs/model.hpp"
#include "support/finite_difference.hpp"

namespace {
using mbobs::runner::StudyFactory;

// The independent coordinates and velocities after one ALI3-P step (penalty as the filter's)
// from (q, q̇) at t, started from the consistent acceleration of that state.
Eigen::VectorXd stepped(const mbobs::Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qp, double t,
                        double dt, double penalty) {
  mbobs::Ali3pOptions options;
  options.penalty = penalty;
  options.startFromGivenAcceleration = true;
  auto stepper = mbobs::makeAli3p(model, options);
  stepper->reset();
  mbobs::State s;
  s.t = t;
  s.q = q;
  s.qp = qp;
  s.qpp.resize(q.size());
  stepper->accelerations(s.q, s.qp, s.t, s.qpp);
  REQUIRE(stepper->step(s, dt).converged);
  const auto& ind = model.independentIndices();
  const auto f = static_cast<Eigen::Index>(ind.size());
  Eigen::VectorXd out(2 * f), z(f), zp(f);
  mbobs::gather(s.q, ind, z);
  mbobs::gather(s.qp, ind, zp);
  out << z, zp;
  return out;
}

// (q, q̇) of `base` with the independent coordinates moved by dz and the independent velocities
// by dzp (f each, in independentIndices() order), the dependent ones from the position and
// velocity problems.
void moved(mbobs::Kinematics& kinematics, const mbobs::Model& model, const mbobs::State& base,
           const Eigen::VectorXd& dz, const Eigen::VectorXd& dzp, Eigen::VectorXd& q, Eigen::VectorXd& qp) {
  const auto& ind = model.independentIndices();
  Eigen::VectorXd zp(static_cast<Eigen::Index>(ind.size()));
  mbobs::gather(base.qp, ind, zp);
  zp += dzp;
  q = base.q;
  mbobs::scatterAdd(dz, ind, q);
  kinematics.setTime(base.t);
  REQUIRE(kinematics.solvePosition(q, false).converged);
  qp.resize(q.size());
  kinematics.solveVelocity(zp, qp);
}

// errorEKF of the shipped car-park study (class, not plugin, for its accessors) on Hall + GPS
// with its parameters changed by `changes` (null removes a key), 100 steps (0.4 s, at 4 m/s) in.
struct SteppedFilter {
  mbobs::runner::Experiment experiment;
  std::unique_ptr<StudyFactory> factory;
  std::unique_ptr<mbobs::Model> model;
  mbobs::SensorSet sensors;
  std::vector<mbobs::Measurement> readings;
  mbobs::filters::ErrorEkf filter;

  explicit SteppedFilter(const nlohmann::json& changes) {
    experiment = mbobs::runner::readExperimentFile(std::string(MBOBS_TEST_SOURCE_DIR) + "/configs/vehicle-parking-lot.json");
    experiment.duration = 0.5;
    auto& parameters = experiment.filters[0].parameters;
    for (auto it = changes.begin(); it != changes.end(); ++it) {
      if (it.value().is_null())
        parameters.erase(it.key());
      else
        parameters[it.key()] = it.value();
    }
    factory = std::make_unique<StudyFactory>(experiment, false);
    const auto truth = factory->truthModel();
    model = factory->filterModel(0);
    const auto g = mbobs::simulateGroundTruth(*truth, *model, experiment.duration, experiment.dt,
                                              experiment.truthFormulation);
    readings = mbobs::synthesizeMeasurements(factory->sensors(*truth, 0, StudyFactory::Side::truth), g,
                                             mbobs::runner::repetitionSeed(experiment.seed, 0));
    sensors = factory->sensors(*model, 0, StudyFactory::Side::filter);
    filter.initialize(factory->filterSetup(*model, sensors, 0, 0));
    for (std::size_t i = 0; i < 100; ++i) filter.step(readings[i]);
  }
};
}  // namespace

TEST_CASE("vehicle observer: the dynamic transition is the linearised ALI3-P step",
          "[vehicle][observer][transition]") {
  // The shipped list leaves x and y out of ∂z̈/∂z (they reach the forces only through the terrain
  // under the tyres); here the whole linearisation is compared, and the list's effect below.
  const auto kinematicOnly = mbobs::runner::readExperimentFile(std::string(MBOBS_TEST_SOURCE_DIR) +
                                                               "/configs/vehicle-parking-lot.json")
                                 .filters[0]
                                 .parameters.at("acceleration_kinematic_dofs");
  // The same corrections as the reference's (no quasi-static response).
  SteppedFilter run({{"transition", "dynamic"},
                     {"sensitivity_refresh_steps", 1},
                     {"quasi_static_dofs", nullptr},
                     {"acceleration_kinematic_dofs", nlohmann::json::array()}});
  const auto& filter = run.filter;
  const auto& bad = run.model;
  const auto& e = run.experiment;

  // Central differences of the step map over the estimated DOFs, in the filter's layout.
  const auto layout = filter.layout();
  const int f = bad->dofCount();
  std::vector<int> estimated;
  for (int j = 0; j < f; ++j)
    if (layout.position[static_cast<std::size_t>(j)] >= 0) estimated.push_back(j);
  const auto e2 = static_cast<Eigen::Index>(2 * estimated.size());
  const auto ne = static_cast<Eigen::Index>(estimated.size());
  const mbobs::State base = filter.estimate();
  const double penalty = filter.resolvedParameters().at("penalty").get<double>();
  mbobs::Kinematics kinematics(*bad);
  // δ = [δz; δż] of the estimated DOFs → their (z, ż) after one step.
  const auto stepMap = [&](const Eigen::VectorXd& delta) {
    Eigen::VectorXd dz = Eigen::VectorXd::Zero(f), dzp = Eigen::VectorXd::Zero(f), q, qp;
    for (Eigen::Index r = 0; r < ne; ++r) {
      dz[estimated[static_cast<std::size_t>(r)]] = delta[r];
      dzp[estimated[static_cast<std::size_t>(r)]] = delta[ne + r];
    }
    moved(kinematics, *bad, base, dz, dzp, q, qp);
    const Eigen::VectorXd next = stepped(*bad, q, qp, base.t, e.dt, penalty);
    Eigen::VectorXd out(e2);
    for (Eigen::Index r = 0; r < ne; ++r) {
      out[r] = next[estimated[static_cast<std::size_t>(r)]];
      out[ne + r] = next[f + estimated[static_cast<std::size_t>(r)]];
    }
    return out;
  };
  // 1e-5 (m, rad, m/s, rad/s): well above the Newton tolerance's 1e-10 m (5e-8 m/s in q̇).
  const Eigen::MatrixXd differenced = mbobs_test::jacobianFD(stepMap, Eigen::VectorXd::Zero(e2), 1e-5);
  Eigen::MatrixXd kinematic = Eigen::MatrixXd::Identity(e2, e2);
  kinematic.topRightCorner(ne, ne).diagonal().setConstant(e.dt);
  const Eigen::MatrixXd& dynamic = filter.transition();
  REQUIRE(dynamic.rows() == e2);
  // The velocity rows carry the tyres: the wheel spins and the chassis velocity relax together
  // within a few milliseconds, which [I Δt·I; 0 I] leaves out entirely.
  const auto velocityRows = [&](const Eigen::MatrixXd& m) { return m.bottomRows(ne); };
  const double scale = velocityRows(differenced).norm();
  const double dynamicError = (velocityRows(dynamic) - velocityRows(differenced)).norm() / scale;
  const double kinematicError = (velocityRows(kinematic) - velocityRows(differenced)).norm() / scale;
  const double wholeError = (dynamic - differenced).norm() / differenced.norm();
  INFO("relative error of the velocity rows: dynamic " << dynamicError << ", kinematic " << kinematicError
                                                       << "; of the whole F: dynamic " << wholeError);
  // The linearisation leaves out ∂M/∂q, ∂R/∂q and the constraint forces (acceleration_sensitivity.hpp).
  CHECK(dynamicError < 0.05);
  CHECK(kinematicError > 10 * dynamicError);
  CHECK(wholeError < 0.05);

  SECTION("acceleration_kinematic_dofs have no position column in the velocity rows") {
    REQUIRE(kinematicOnly.size() == 2);
    auto listed = run.factory->filterSetup(*bad, run.sensors, 0, 0);
    listed.parameters["acceleration_kinematic_dofs"] = kinematicOnly;
    mbobs::filters::ErrorEkf withList;
    withList.initialize(listed);
    for (std::size_t i = 0; i < 5; ++i) withList.step(run.readings[i]);
    for (const auto& name : kinematicOnly) {
      const int position = mbobs::filters::dofPosition(*bad, name.get<std::string>(), "test");
      const int column = layout.position[static_cast<std::size_t>(position)];
      CHECK(withList.transition().col(column).bottomRows(ne).isZero());
      CHECK(differenced.col(column).bottomRows(ne).norm() > 1.0);  // what the list leaves out
    }
  }
}

TEST_CASE("vehicle observer: with quasi_static_dofs a correction of x, y keeps the tyre loads",
          "[vehicle][observer][quasi-static]") {
  SteppedFilter run({{"quasi_static_dofs", {"x", "y"}}, {"sensitivity_refresh_steps", 1}});
  const auto& filter = run.filter;
  const auto& bad = run.model;
  const Eigen::MatrixXd response = filter.quasiStaticResponse();
  const int f = bad->dofCount();
  const auto layout = filter.layout();
  std::vector<int> excluded;  // positions in independentIndices(), the response's rows
  for (int j = 0; j < f; ++j)
    if (layout.position[static_cast<std::size_t>(j)] < 0) excluded.push_back(j);
  REQUIRE(response.rows() == static_cast<Eigen::Index>(excluded.size()));
  REQUIRE(response.cols() == 2);

  // The car moved 5 cm along x at the estimate: with z, pitch, roll and the travels held, and
  // with them moved by the response. Tyre loads from the model's outputs.
  const auto names = bad->outputNames();
  std::vector<Eigen::Index> loads;
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k].rfind("tyre_load_", 0) == 0) loads.push_back(static_cast<Eigen::Index>(k));
  REQUIRE(loads.size() == 4);
  const mbobs::State base = filter.estimate();
  mbobs::Kinematics kinematics(*bad);
  const int x = mbobs::filters::dofPosition(*bad, "x", "test");
  const auto tyreLoads = [&](double dx, bool follow) {
    Eigen::VectorXd dz = Eigen::VectorXd::Zero(f), q, qp, y(static_cast<Eigen::Index>(names.size()));
    dz[x] = dx;
    if (follow)
      for (std::size_t a = 0; a < excluded.size(); ++a)
        dz[excluded[a]] = response(static_cast<Eigen::Index>(a), 0) * dx;
    moved(kinematics, *bad, base, dz, Eigen::VectorXd::Zero(f), q, qp);
    bad->outputs(q, qp, base.qpp, base.t, y);
    Eigen::VectorXd out(4);
    for (std::size_t k = 0; k < 4; ++k) out[static_cast<Eigen::Index>(k)] = y[loads[k]];
    return out;
  };
  const Eigen::VectorXd before = tyreLoads(0.0, false);
  const double held = (tyreLoads(0.05, false) - before).cwiseAbs().maxCoeff();
  const double followed = (tyreLoads(0.05, true) - before).cwiseAbs().maxCoeff();
  INFO("largest tyre-load change for a 5 cm move in x: z, pitch, roll, travels held " << held << " N, moved by "
                                                                                     << "the response " << followed << " N");
  // On the car park's 1-2 % slope a 5 cm move changes the ground height under the tyres by about
  // a millimetre, ~100 N at 160 kN/m; the response removes that to first order.
  CHECK(held > 20.0);
  CHECK(followed < 0.1 * held);
}

// No filter step allocates: every workspace is sized in initialize(). malloc is interposed in
// this executable, so allocations anywhere (the filter, core, Eigen, the standard library)
// are counted while `counting` is set.
#include <atomic>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "protocol.hpp"
#ifdef HAVE_MBOBS_FILTER_ERROREKF
#include "error_ekf.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_ERROREKF_FE
#include "error_ekf_fe.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_DEKF
#include "dekf.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_UKF
#include "ukf.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_SSUKF
#include "ssukf.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_CEKF
#include "cekf.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_SCKF
#include "sckf.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_DIEKFPM
#include "diekf_pm.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_DEKFPROJECTIONS
#include "dekf_projections.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_DIEKFACC
#include "diekf_acc.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_CEKF_TR
#include "cekf_tr.hpp"
#endif

#if defined(HAVE_MBOBS_FILTER_ERROREKF_EJ) && defined(HAVE_MBOBS_FILTER_DIRECT_EEKF_FJ) && \
    defined(HAVE_MBOBS_FILTER_DIRECT_EEKF_FE) && defined(HAVE_MBOBS_FILTER_AERROREKF) &&  \
    defined(HAVE_MBOBS_FILTER_ERROREKF_SHAPING)
#define MBOBS_TEST_ERROREKF_FAMILY 1
#include "error_ekf_family.hpp"
#endif

#include "support/bead_on_rotating_rod.hpp"
#include "support/malloc_counter.hpp"

namespace {
using mbobs_test::allocations;
using mbobs_test::counting;
}  // namespace

namespace {

struct Candidate {
  std::string name;
  std::function<std::unique_ptr<mbobs::Filter>()> make;
};

std::vector<Candidate> candidates() {
  std::vector<Candidate> out;
#ifdef HAVE_MBOBS_FILTER_ERROREKF
  out.push_back({"errorEKF", [] { return std::make_unique<mbobs::filters::ErrorEkf>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_ERROREKF_FE
  out.push_back({"errorEKF_FE", [] { return std::make_unique<mbobs::filters::ErrorEkfFe>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_DEKF
  out.push_back({"DEKF", [] { return std::make_unique<mbobs::filters::Dekf>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_UKF
  out.push_back({"UKF", [] { return std::make_unique<mbobs::filters::Ukf>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_SSUKF
  out.push_back({"SSUKF", [] { return std::make_unique<mbobs::filters::Ssukf>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_CEKF
  out.push_back({"CEKF", [] { return std::make_unique<mbobs::filters::Cekf>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_SCKF
  out.push_back({"SCKF", [] { return std::make_unique<mbobs::filters::Sckf>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_DIEKFPM
  out.push_back({"DIEKFpm", [] { return std::make_unique<mbobs::filters::DiekfPm>(); }});
#endif
#ifdef MBOBS_TEST_ERROREKF_FAMILY
  for (const auto& member : testing::errorEkfFamily()) out.push_back({member.name, member.make});
#endif
#ifdef HAVE_MBOBS_FILTER_DEKFPROJECTIONS
  out.push_back({"DEKFprojections", [] { return std::make_unique<mbobs::filters::DekfProjections>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_DIEKFACC
  out.push_back({"DIEKFacc", [] { return std::make_unique<mbobs::filters::DiekfAcc>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_CEKF_TR
  out.push_back({"CEKF_TR", [] { return std::make_unique<mbobs::filters::CekfTr>(); }});
#endif
  return out;
}

long allocationsOverSteps(mbobs::Filter& filter, const std::vector<mbobs::Measurement>& readings,
                          std::size_t first, std::size_t count) {
  allocations = 0;
  counting = true;
  for (std::size_t i = first; i < first + count; ++i) filter.step(readings[i]);
  counting = false;
  return allocations.load();
}

}  // namespace

TEST_CASE("no filter step allocates memory", "[filters][allocation]") {
  if (!MBOBS_COUNT_ALLOCATIONS) {
    WARN("allocation counting is disabled under AddressSanitizer");
    return;
  }
  // rodarray1dof: redundant constraints, the kinematics' least-squares path and the filters
  // that see it through independent rows.
  for (const std::string model : {"fourbar", "fivebar", "rodarray1dof"}) {
    // Readings at every step on one sensor, every 3rd on the other: steps with all, some and
    // no channels available.
    std::vector<testing::SensorRequest> sensors;
    if (model == "fourbar")
      sensors = {{"gyroscope", {{"attach", "coupler"}}}, {"encoder", {{"attach", "crank"}, {"period_s", 0.015}}}};
    else if (model == "fivebar")
      sensors = {{"encoder", {{"attach", "crank1"}}}, {"encoder", {{"attach", "crank2"}, {"period_s", 0.015}}}};
    else
      sensors = {{"encoder", {{"attach", "rod1"}}}, {"encoder", {{"attach", "x1"}, {"period_s", 0.015}}}};
    testing::Protocol protocol(model, sensors, 3, 0.5);
    for (const auto& candidate : candidates()) {
      INFO(model << " " << candidate.name);
      auto filter = candidate.make();
      auto setup = protocol.setup;
      // Lagrange-Baumgarte, the sigma-point filters' default, refuses redundant constraints.
      if (model == "rodarray1dof" && (candidate.name == "UKF" || candidate.name == "SSUKF"))
        setup.parameters = {{"integrator", "ali3p"}};
      filter->initialize(setup);
      for (std::size_t i = 0; i < 10; ++i) filter->step(protocol.measurements[i]);  // warm-up
      CHECK(allocationsOverSteps(*filter, protocol.measurements, 10, 60) == 0);
    }
  }
}

#ifdef HAVE_MBOBS_SENSOR_ENCODER
TEST_CASE("no filter step allocates memory on a model with driving constraints", "[filters][allocation][driving]") {
  if (!MBOBS_COUNT_ALLOCATIONS) {
    WARN("allocation counting is disabled under AddressSanitizer");
    return;
  }
  // The bead on a rotating rod, b(t) = ωt in the rod's row: encoders on x (every step) and y (every
  // 3rd step), the truth starting 0.1 m further out.
  const mbobs_test::BeadOnRotatingRod truth(2.0, 0.5), model(2.0, 0.6);
  mbobs::SensorSet truthSensors, sensors;
  for (const auto* on : {&truth, &model}) {
    auto& set = on == &truth ? truthSensors : sensors;
    set.add(testing::makeSensor({"encoder", {{"attach", "x"}, {"sigma", 0.01}}}, *on));
    set.add(testing::makeSensor({"encoder", {{"attach", "y"}, {"sigma", 0.01}, {"period_s", 0.015}}}, *on));
  }
  const auto groundTruth = mbobs::simulateGroundTruth(truth, model, 0.5, 5e-3);
  const auto readings = mbobs::synthesizeMeasurements(truthSensors, groundTruth, 3);
  const nlohmann::json noise{{"init_var_z", 0.01}, {"init_var_zp", 0.01}, {"transition_noise_zpp", 1.0}};
  const auto setup = mbobs::makeFilterSetup(model, sensors, Eigen::VectorXd::Ones(2), 5e-3, noise);
  for (const auto& candidate : candidates()) {
    INFO(candidate.name);
    auto filter = candidate.make();
    try {
      filter->initialize(setup);
    } catch (const mbobs::InputError& refusal) {
      WARN(candidate.name << " refuses the driven model: " << refusal.what());
      continue;
    }
    for (std::size_t i = 0; i < 10; ++i) filter->step(readings[i]);  // warm-up
    CHECK(allocationsOverSteps(*filter, readings, 10, 60) == 0);
  }
}
#endif

#ifdef HAVE_MBOBS_FILTER_ERROREKF
TEST_CASE("errorEKF's sequential updates, gates, excluded DOFs and every correction allocate nothing",
          "[filters][allocation]") {
  if (!MBOBS_COUNT_ALLOCATIONS) {
    WARN("allocation counting is disabled under AddressSanitizer");
    return;
  }
  testing::Protocol protocol("fivebar",
                             {{"encoder", {{"attach", "crank1"}}},
                              {"gyroscope", {{"attach", "coupler1"}, {"period_s", 0.015}}}},
                             3, 0.5);
  const auto names = protocol.filterModel->coordinateNames();
  const std::string second = names[static_cast<std::size_t>(protocol.filterModel->independentIndices()[1])];
  protocol.setup.gateChi2 = Eigen::VectorXd::Constant(2, 3.84);
  for (const char* update : {"batch", "sequential"})
    for (const char* correction : {"first_order", "projected", "position_problem"}) {
      INFO(update << " " << correction);
      auto setup = protocol.setup;
      setup.parameters = {{"update", update}, {"correction", correction}, {"excluded_dofs", {second}}};
      mbobs::filters::ErrorEkf filter;
      filter.initialize(setup);
      for (std::size_t i = 0; i < 10; ++i) filter.step(protocol.measurements[i]);  // warm-up
      CHECK(allocationsOverSteps(filter, protocol.measurements, 10, 60) == 0);
    }
}
#endif

#ifdef HAVE_MBOBS_FILTER_SSUKF
TEST_CASE("SSUKF's steps on several threads, with an excluded DOF, allocate nothing", "[filters][allocation]") {
  if (!MBOBS_COUNT_ALLOCATIONS) {
    WARN("allocation counting is disabled under AddressSanitizer");
    return;
  }
  testing::Protocol protocol("fivebar", testing::kCrankEncoders, 3, 0.5);
  const auto names = protocol.filterModel->coordinateNames();
  const std::string second = names[static_cast<std::size_t>(protocol.filterModel->independentIndices()[1])];
  for (const char* integrator : {"trapezoidal", "ali3p"}) {
    INFO(integrator);
    auto setup = protocol.setup;
    setup.parameters = {{"threads", 2}, {"integrator", integrator}, {"excluded_dofs", {second}}};
    mbobs::filters::Ssukf filter;
    filter.initialize(setup);
    for (std::size_t i = 0; i < 10; ++i) filter.step(protocol.measurements[i]);  // warm-up
    CHECK(allocationsOverSteps(filter, protocol.measurements, 10, 60) == 0);
  }
}
#endif

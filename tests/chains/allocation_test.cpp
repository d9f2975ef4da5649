// No filter step allocates on the scalable chains either: malloc is interposed in this
// executable, so allocations anywhere (filter, core, CHOLMOD, KLU, Eigen, the standard library)
// are counted while `counting` is set. errorEKF must allocate nothing on every chain and size
// (on the sparse path from n = 5 on). Every filter must allocate nothing on the small chains;
// on the large ones the dense O(n³) filters may (Eigen takes the blocking workspace of large
// matrix products from the heap): their counts are reported, as in bench_filters' allocs/step.
#include <atomic>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "mbobs/estimation.hpp"
#include "mbobs/filter.hpp"
#ifdef HAVE_MBOBS_MODEL_NBAR_CHAIN
#include "nbar_chain.hpp"
#endif
#ifdef HAVE_MBOBS_MODEL_PENDULUM_CHAIN
#include "pendulum_chain.hpp"
#endif
#include "encoder.hpp"
#include "gyroscope.hpp"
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
#ifdef HAVE_MBOBS_FILTER_CEKF
#include "cekf.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_SCKF
#include "sckf.hpp"
#endif
#ifdef HAVE_MBOBS_FILTER_DIEKFPM
#include "diekf_pm.hpp"
#endif

#include "support/malloc_counter.hpp"

using mbobs_test::allocations;
using mbobs_test::counting;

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
#ifdef HAVE_MBOBS_FILTER_CEKF
  out.push_back({"CEKF", [] { return std::make_unique<mbobs::filters::Cekf>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_SCKF
  out.push_back({"SCKF", [] { return std::make_unique<mbobs::filters::Sckf>(); }});
#endif
#ifdef HAVE_MBOBS_FILTER_DIEKFPM
  out.push_back({"DIEKFpm", [] { return std::make_unique<mbobs::filters::DiekfPm>(); }});
#endif
  return out;
}

// Truth, filter model with the protocol's errors, sensors on both, 0.5 s of readings: gyroscopes
// reading at every step on the given bodies and an encoder on link1 reading every third step,
// so steps with all and with some channels occur.
struct ChainScenario {
  std::unique_ptr<mbobs::Model> truth, filterModel;
  mbobs::SensorSet truthSensors, filterSensors;
  std::vector<mbobs::Measurement> readings;
  mbobs::FilterSetup setup;
  nlohmann::json errorEkf;  ///< parameters for errorEKF and errorEKF_FE

  ChainScenario(std::unique_ptr<mbobs::Model> model, const std::vector<std::string>& gyroscopeBodies,
                nlohmann::json errorEkfParameters = nlohmann::json::object()) {
    errorEkf = std::move(errorEkfParameters);
    truth = std::move(model);
    mbobs::ModelErrors errors;
    errors.kinds = {mbobs::ModelErrors::Kind::gravity, mbobs::ModelErrors::Kind::initialPosition};
    filterModel = truth->withErrors(errors);
    for (const auto& body : gyroscopeBodies) {
      const nlohmann::json gyroscope = {{"attach", body}};
      truthSensors.add(std::make_unique<mbobs::sensors::Gyroscope>(*truth, gyroscope));
      filterSensors.add(std::make_unique<mbobs::sensors::Gyroscope>(*filterModel, gyroscope));
    }
    const nlohmann::json encoder = {{"attach", "link1"}, {"period_s", 0.015}};
    truthSensors.add(std::make_unique<mbobs::sensors::Encoder>(*truth, encoder));
    filterSensors.add(std::make_unique<mbobs::sensors::Encoder>(*filterModel, encoder));
    const auto groundTruth = mbobs::simulateGroundTruth(*truth, *filterModel, 0.5, 5e-3);
    readings = mbobs::synthesizeMeasurements(truthSensors, groundTruth, 3);
    setup = mbobs::makeFilterSetup(*filterModel, filterSensors,
                                   Eigen::VectorXd::Ones(filterSensors.dimension()), 5e-3,
                                   nlohmann::json::object());
  }
};

// Allocations over steps 10 … 69 after 10 warm-up steps; −1 if the filter threw.
long allocationsInSteps(const Candidate& candidate, const ChainScenario& scenario, std::string& failure) {
  try {
    auto filter = candidate.make();
    auto setup = scenario.setup;
    if (candidate.name.rfind("errorEKF", 0) == 0) setup.parameters = scenario.errorEkf;
    filter->initialize(setup);
    for (std::size_t i = 0; i < 10; ++i) filter->step(scenario.readings[i]);
    allocations = 0;
    counting = true;
    for (std::size_t i = 10; i < 70; ++i) filter->step(scenario.readings[i]);
    counting = false;
    return allocations.load();
  } catch (const std::exception& e) {
    counting = false;
    failure = e.what();
    return -1;
  }
}

void checkChain(const ChainScenario& scenario, bool large) {
  for (const auto& candidate : candidates()) {
    std::string failure;
    const long count = allocationsInSteps(candidate, scenario, failure);
    INFO(scenario.filterModel->name() << " n = " << scenario.filterModel->coordinateCount() << " "
                                      << candidate.name << ": " << count << " allocations in 60 steps");
    if (count < 0) {
      WARN(candidate.name << " on " << scenario.filterModel->name() << " (n = "
                          << scenario.filterModel->coordinateCount() << ") failed: " << failure);
      CHECK(candidate.name != "errorEKF");
      continue;
    }
    if (!large || candidate.name == "errorEKF") {
      CHECK(count == 0);
    } else if (count > 0) {
      WARN(candidate.name << " on " << scenario.filterModel->name() << " (n = "
                          << scenario.filterModel->coordinateCount() << "): " << count
                          << " heap allocations in 60 steps");
    }
  }
}

}  // namespace

#ifdef HAVE_MBOBS_MODEL_NBAR_CHAIN
TEST_CASE("no filter step allocates on the closed chain", "[chains][allocation]") {
  if (!MBOBS_COUNT_ALLOCATIONS) {
    WARN("allocation counting is disabled under AddressSanitizer");
    return;
  }
  for (int links : {3, 8, 64}) {
    const ChainScenario scenario(
        std::make_unique<mbobs::models::NBarChain>(mbobs::models::NBarChainParameters(links)),
        {"link" + std::to_string(links)});
    checkChain(scenario, links > 8);
  }
}
#endif

#ifdef HAVE_MBOBS_MODEL_PENDULUM_CHAIN
TEST_CASE("no filter step allocates on the pendulum chain", "[chains][allocation]") {
  if (!MBOBS_COUNT_ALLOCATIONS) {
    WARN("allocation counting is disabled under AddressSanitizer");
    return;
  }
  for (int links : {2, 4, 16}) {
    std::vector<std::string> everyLink;  // N DOFs need N readings
    for (int k = 1; k <= links; ++k) everyLink.push_back("link" + std::to_string(k));
    // The encoder's first corrections of the π/16 initial error are large; a first-order
    // correction (q += R δz) of them leaves the open chain too far off its constraints for the
    // next ALI3-P step on both linear-algebra paths, so errorEKF corrects through the position
    // problem here.
    const ChainScenario scenario(
        std::make_unique<mbobs::models::PendulumChain>(mbobs::models::PendulumChainParameters(links)),
        everyLink, {{"correction", "position_problem"}});
    checkChain(scenario, links > 4);
  }
}
#endif

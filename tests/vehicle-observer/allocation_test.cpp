// errorEKF's steps on the vehicle with the shipped options (heading_velocity, the dynamic
// acceleration Jacobian, excluded DOFs and their quasi-static response, sequential updates, the
// position problem) allocate nothing, the first step included; so do those of the filters with their own
// constraint problems (CEKF, SCKF, DIEKFpm, DEKFprojections) with the steering's b(t) and M(q).
#include <catch2/catch.hpp>

#include "mbobs/estimation.hpp"
#include "mbobs/runner/experiment.hpp"
#include "mbobs/runner/grid.hpp"
#include "mbobs/runner/instantiate.hpp"
#include "support/malloc_counter.hpp"

namespace {
// The first `duration` seconds of the drive of configs/<config>: the experiment (which the factory
// refers to), the truth, the filter's model and the ground truth.
struct ShortDrive {
  mbobs::runner::Experiment e;
  mbobs::runner::StudyFactory factory;
  std::unique_ptr<mbobs::Model> truth, bad;
  mbobs::GroundTruth g;
  ShortDrive(const std::string& config, double duration)
      : e(withDuration(mbobs::runner::readExperimentFile(std::string(MBOBS_TEST_SOURCE_DIR) + "/configs/" + config),
                       duration)),
        factory(e, false),
        truth(factory.truthModel()),
        bad(factory.filterModel(0)),
        g(mbobs::simulateGroundTruth(*truth, *bad, e.duration, e.dt, e.truthFormulation)) {}
  static mbobs::runner::Experiment withDuration(mbobs::runner::Experiment experiment, double duration) {
    experiment.duration = duration;
    return experiment;
  }
};
}  // namespace

TEST_CASE("vehicle observer: errorEKF's steps allocate nothing on either sensor set", "[vehicle][observer][allocation]") {
  if (!MBOBS_COUNT_ALLOCATIONS) {
    WARN("allocation counting is disabled under AddressSanitizer");
    return;
  }
  ShortDrive drive("vehicle-parking-lot.json", 0.5);
  const auto& [e, factory, truth, bad, g] = drive;
  for (int set = 0; set < 2; ++set) {
    INFO("sensor set " << e.sensorSets[static_cast<std::size_t>(set)].name);
    const auto readings = mbobs::synthesizeMeasurements(
        factory.sensors(*truth, set, mbobs::runner::StudyFactory::Side::truth), g, mbobs::runner::repetitionSeed(e.seed, 0));
    const auto sensors = factory.sensors(*bad, set, mbobs::runner::StudyFactory::Side::filter);
    auto filter = factory.filter(0);
    filter->initialize(factory.filterSetup(*bad, sensors, 0, set));
    // From the first step on: the workspaces, factorizations included, are sized by initialize().
    mbobs_test::allocations = 0;
    mbobs_test::counting = true;
    for (std::size_t i = 0; i < readings.size(); ++i) filter->step(readings[i]);  // GPS at every 5th step
    mbobs_test::counting = false;
    CHECK(mbobs_test::allocations.load() == 0);
  }
}

TEST_CASE("vehicle observer: the steps of CEKF, SCKF, DIEKFpm and DEKFprojections allocate nothing on the car",
          "[vehicle][observer][allocation][driving]") {
  if (!MBOBS_COUNT_ALLOCATIONS) {
    WARN("allocation counting is disabled under AddressSanitizer");
    return;
  }
  // Their entries of comparison-vehicle.json: b, ḃ, b̈ and M(q) live in workspaces sized once.
  ShortDrive drive("comparison-vehicle.json", 0.2);
  const auto& [e, factory, truth, bad, g] = drive;
  int checked = 0;
  for (std::size_t f = 0; f < e.filters.size(); ++f) {
    const auto& plugin = e.filters[f].plugin;
    if (plugin != "CEKF" && plugin != "SCKF" && plugin != "DIEKFpm" && plugin != "DEKFprojections") continue;
    for (int set = 0; set < 2; ++set) {
      INFO(e.filters[f].name << " on " << e.sensorSets[static_cast<std::size_t>(set)].name);
      const auto readings = mbobs::synthesizeMeasurements(
          factory.sensors(*truth, set, mbobs::runner::StudyFactory::Side::truth), g, mbobs::runner::repetitionSeed(e.seed, 0));
      const auto sensors = factory.sensors(*bad, set, mbobs::runner::StudyFactory::Side::filter);
      auto filter = factory.filter(static_cast<int>(f));
      filter->initialize(factory.filterSetup(*bad, sensors, static_cast<int>(f), set));
      mbobs_test::allocations = 0;
      mbobs_test::counting = true;
      for (std::size_t i = 0; i < readings.size(); ++i) filter->step(readings[i]);  // from the first step
      mbobs_test::counting = false;
      CHECK(mbobs_test::allocations.load() == 0);
      ++checked;
    }
  }
  CHECK(checked == 8);
}

// errorEKF's steps on the vehicle with the shipped options (heading_velocity, the dynamic
// acceleration Jacobian, excluded DOFs and their quasi-static response, sequential updates, the
// position problem) allocate nothing, the first step included; so do those of the filters with their own
// constraint problems (CEKF, SCKF, DIEKFpm, DEKFprojections) with the steering's b(t) and M(q).
#include <catch2/catch.hpp>

#include "mbobs/estimation.hpp"
#include "mbobs/runner/experiment.hpp"
#include "mbobs/runner/grid.hpp"
#include "mbobs/runner/instantiate.hpp"
#include "car_park_scenario.hpp"
#include "support/malloc_counter.hpp"

namespace {
// The first `duration` seconds of the drive of configs/<config>.
mbobs::runner::Experiment shortDrive(const std::string& config, double duration) {
  auto e = mbobs::runner::readExperimentFile(std::string(MBOBS_TEST_SOURCE_DIR) + "/configs/" + config);
  e.duration = duration;
  return e;
}

// The steps of `filter` of the experiment on sensor set `set`, the first included, allocate nothing.
void checkStepsAllocateNothing(const mbobs::runner::Experiment& e, int filter, int set) {
  const mbobs_test::CarParkScenario scenario(e, set);
  auto f = scenario.factory->filter(filter);
  f->initialize(scenario.factory->filterSetup(*scenario.model, scenario.sensors, filter, set));
  // From the first step on: the workspaces, factorizations included, are sized by initialize().
  mbobs_test::allocations = 0;
  mbobs_test::counting = true;
  for (const auto& reading : scenario.readings) f->step(reading);
  mbobs_test::counting = false;
  CHECK(mbobs_test::allocations.load() == 0);
}
}  // namespace

TEST_CASE("vehicle observer: errorEKF's steps allocate nothing on either sensor set", "[vehicle][observer][allocation]") {
  if (!MBOBS_COUNT_ALLOCATIONS) {
    WARN("allocation counting is disabled under AddressSanitizer");
    return;
  }
  const auto e = shortDrive("vehicle-parking-lot.json", 0.5);
  for (int set = 0; set < 2; ++set) {  // GPS at every 5th step
    INFO("sensor set " << e.sensorSets[static_cast<std::size_t>(set)].name);
    checkStepsAllocateNothing(e, 0, set);
  }
}

TEST_CASE("vehicle observer: the steps of CEKF, SCKF, DIEKFpm and DEKFprojections allocate nothing on the car",
          "[vehicle][observer][allocation][driving]") {
  if (!MBOBS_COUNT_ALLOCATIONS) {
    WARN("allocation counting is disabled under AddressSanitizer");
    return;
  }
  // Their entries of comparison-vehicle.json: b, ḃ, b̈ and M(q) live in workspaces sized once.
  const auto e = shortDrive("comparison-vehicle.json", 0.2);
  int checked = 0;
  for (std::size_t f = 0; f < e.filters.size(); ++f) {
    const auto& plugin = e.filters[f].plugin;
    if (plugin != "CEKF" && plugin != "SCKF" && plugin != "DIEKFpm" && plugin != "DEKFprojections") continue;
    for (int set = 0; set < 2; ++set) {
      INFO(e.filters[f].name << " on " << e.sensorSets[static_cast<std::size_t>(set)].name);
      checkStepsAllocateNothing(e, static_cast<int>(f), set);
      ++checked;
    }
  }
  CHECK(checked == 8);
}

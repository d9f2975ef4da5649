// errorEKF's steps on the vehicle with the shipped options (heading_velocity, the dynamic
// acceleration Jacobian, excluded DOFs and their quasi-static response, sequential updates, the
// position problem) allocate nothing, the first step included.
#include <catch2/catch.hpp>

#include "mbobs/estimation.hpp"
#include "mbobs/runner/experiment.hpp"
#include "mbobs/runner/grid.hpp"
#include "mbobs/runner/instantiate.hpp"
#include "support/malloc_counter.hpp"

TEST_CASE("vehicle observer: errorEKF's steps allocate nothing on either sensor set", "[vehicle][observer][allocation]") {
  if (!MBOBS_COUNT_ALLOCATIONS) {
    WARN("allocation counting is disabled under AddressSanitizer");
    return;
  }
  auto e = mbobs::runner::readExperimentFile(std::string(MBOBS_TEST_SOURCE_DIR) + "/configs/vehicle-parking-lot.json");
  e.duration = 0.5;
  mbobs::runner::StudyFactory factory(e, false);
  const auto truth = factory.truthModel();
  const auto bad = factory.filterModel(0);
  const auto g = mbobs::simulateGroundTruth(*truth, *bad, e.duration, e.dt, e.truthFormulation);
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

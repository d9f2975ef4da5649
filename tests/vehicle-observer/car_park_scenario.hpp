#pragma once
// The car-park study of configs/vehicle-parking-lot.json as the observer tests drive it: the
// truth and the filter's model from the experiment's factory, the ground truth, the synthesized
// readings of one sensor set (repetition 0) and that set's sensors on the filter's model.
#include <memory>
#include <string>
#include <vector>

#include "mbobs/estimation.hpp"
#include "mbobs/runner/experiment.hpp"
#include "mbobs/runner/grid.hpp"
#include "mbobs/runner/instantiate.hpp"

namespace mbobs_test {

struct CarParkScenario {
  std::unique_ptr<mbobs::runner::StudyFactory> factory;
  std::unique_ptr<mbobs::Model> truth, model;
  mbobs::GroundTruth g;
  std::vector<mbobs::Measurement> readings;
  mbobs::SensorSet sensors;

  // The factory keeps a reference to `experiment`, which must outlive this; its duration sets
  // the length of the drive.
  CarParkScenario(const mbobs::runner::Experiment& experiment, int set)
      : factory(std::make_unique<mbobs::runner::StudyFactory>(experiment, false)),
        truth(factory->truthModel()),
        model(factory->filterModel(0)),
        g(mbobs::simulateGroundTruth(*truth, *model, experiment.duration, experiment.dt, experiment.truthFormulation)),
        readings(mbobs::synthesizeMeasurements(factory->sensors(*truth, set, mbobs::runner::StudyFactory::Side::truth), g,
                                               mbobs::runner::repetitionSeed(experiment.seed, 0))),
        sensors(factory->sensors(*model, set, mbobs::runner::StudyFactory::Side::filter)) {}
};

}  // namespace mbobs_test

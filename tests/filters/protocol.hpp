#pragma once
// The reference protocol of spec §5/§7.1 for filter tests: exact model as truth, the model
// with errors [gravity, initial position] at scale 1 for the filter, Δt = 5 ms, 10 s, a
// reading every step, seed fixed. Sensors are built from their static libraries.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mbobs/estimation.hpp"
#include "mbobs/filter.hpp"
#include "mbobs/model.hpp"
#include "mbobs/sensor_set.hpp"

namespace testing {

struct SensorRequest {
  std::string plugin;  // "gyroscope", "encoder", "accelerometer", ...
  nlohmann::json parameters;
};

struct Protocol {
  std::unique_ptr<mbobs::Model> truth, filterModel;
  mbobs::SensorSet truthSensors, filterSensors;
  mbobs::GroundTruth groundTruth;
  std::vector<mbobs::Measurement> measurements;
  mbobs::FilterSetup setup;

  /// model: "fourbar" or "fivebar".
  Protocol(const std::string& model, const std::vector<SensorRequest>& sensors,
           std::uint64_t seed = 10, double duration = 10.0, double dt = 5e-3);
  mbobs::EstimationResult run(const std::function<std::unique_ptr<mbobs::Filter>()>& make,
                              const nlohmann::json& parameters = nlohmann::json::object(),
                              bool keepHistory = false);
};

std::unique_ptr<mbobs::Sensor> makeSensor(const SensorRequest& request, const mbobs::Model& model);
std::unique_ptr<mbobs::Model> makeModel(const std::string& name);

}  // namespace testing

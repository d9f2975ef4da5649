#pragma once
// The reference protocol of the toolbox's demo_run_observer_offline.m for filter tests: exact model
// as truth, the model with errors [gravity, initial position] at scale 1 for the filter, Δt = 5 ms,
// 10 s, a reading every step, seed fixed. Sensors are built from their static libraries.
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

  /// model: "fourbar", "fivebar" or "rodarray1dof" (the mechanism file, with redundant constraints).
  Protocol(const std::string& model, const std::vector<SensorRequest>& sensors,
           std::uint64_t seed = 10, double duration = 10.0, double dt = 5e-3);
  /// The filter `make` builds, run with `parameters` on this protocol; `repetitions` > 1 takes
  /// the median time of that many runs (the accuracy is the first run's).
  mbobs::EstimationResult run(const std::function<std::unique_ptr<mbobs::Filter>()>& make,
                              const nlohmann::json& parameters = nlohmann::json::object(),
                              bool keepHistory = false, int repetitions = 1) const;
};

// Sensor sets of the reference protocol's cases (those the toolbox was run with under GNU Octave).
inline const std::vector<SensorRequest> kCouplerGyro{{"gyroscope", {{"attach", "coupler"}}}};
inline const std::vector<SensorRequest> kCrankEncoders{{"encoder", {{"attach", "crank1"}}},
                                                       {"encoder", {{"attach", "crank2"}}}};
inline const std::vector<SensorRequest> kCouplerGyros{{"gyroscope", {{"attach", "coupler1"}}},
                                                      {"gyroscope", {{"attach", "coupler2"}}}};

/// One line for the test log: the RMSEs, the uncorrected model's, the time a step, the filter's
/// health counters and NEES, and where it diverged if it did.
std::string describe(const std::string& label, const mbobs::EstimationResult& r);
/// Not diverged and a position RMSE below a tenth of the uncorrected model's.
bool tracks(const mbobs::EstimationResult& r);
/// Stricter than tracks(): a run that loses track late can still be below a tenth of the
/// uncorrected model's error; 0.2 rad is five times the table's RMSE.
bool keepsTrack(const mbobs::EstimationResult& r);
/// measured within a factor 2 of table.
bool withinFactor2(double measured, double table);
/// The same q, qp and qpp histories, bit for bit.
bool sameHistory(const mbobs::EstimationResult& a, const mbobs::EstimationResult& b);
#ifdef HAVE_MBOBS_MODEL_FIVEBAR
/// The protocol's run (history kept) of the filter `make` builds, but on a filter model with
/// the reference's Φq_times_qp_q bug (toolbox behaviour #1 of docs/filters.md), with the sensors of
/// `requests`.
mbobs::EstimationResult runOnBuggedFiveBar(const std::function<std::unique_ptr<mbobs::Filter>()>& make,
                                           const Protocol& protocol,
                                           const std::vector<SensorRequest>& requests);
#endif

std::unique_ptr<mbobs::Sensor> makeSensor(const SensorRequest& request, const mbobs::Model& model);
std::unique_ptr<mbobs::Model> makeModel(const std::string& name);

}  // namespace testing

#include "protocol.hpp"

#include <sstream>

#include "mbobs/error.hpp"
#ifdef HAVE_MBOBS_MODEL_FOURBAR
#include "fourbar.hpp"
#endif
#ifdef HAVE_MBOBS_MODEL_FIVEBAR
#include "fivebar.hpp"
#endif
#ifdef HAVE_MBOBS_MODEL_PLANAR
#include "planar_model.hpp"
#include "support/mechanism_files.hpp"
#endif
#ifdef HAVE_MBOBS_SENSOR_GYROSCOPE
#include "gyroscope.hpp"
#endif
#ifdef HAVE_MBOBS_SENSOR_ENCODER
#include "encoder.hpp"
#endif
#ifdef HAVE_MBOBS_SENSOR_ACCELEROMETER
#include "accelerometer.hpp"
#endif

namespace testing {

std::unique_ptr<mbobs::Model> makeModel(const std::string& name) {
#ifdef HAVE_MBOBS_MODEL_FOURBAR
  if (name == "fourbar") return std::make_unique<mbobs::models::FourBar>();
#endif
#ifdef HAVE_MBOBS_MODEL_FIVEBAR
  if (name == "fivebar") return std::make_unique<mbobs::models::FiveBar>();
#endif
#ifdef HAVE_MBOBS_MODEL_PLANAR
  if (name == "rodarray1dof")  // redundant constraints: configs/mechanisms/rodarray1dof.json
    return mbobs::models::planar::loadPlanarModel(mbobs_test::mechanismFile("rodarray1dof.json"));
#endif
  throw mbobs::InputError("test protocol: no model " + name);
}

std::unique_ptr<mbobs::Sensor> makeSensor(const SensorRequest& r, const mbobs::Model& model) {
#ifdef HAVE_MBOBS_SENSOR_GYROSCOPE
  if (r.plugin == "gyroscope") return std::make_unique<mbobs::sensors::Gyroscope>(model, r.parameters);
#endif
#ifdef HAVE_MBOBS_SENSOR_ENCODER
  if (r.plugin == "encoder") return std::make_unique<mbobs::sensors::Encoder>(model, r.parameters);
#endif
#ifdef HAVE_MBOBS_SENSOR_ACCELEROMETER
  if (r.plugin == "accelerometer")
    return std::make_unique<mbobs::sensors::Accelerometer>(model, r.parameters);
#endif
  throw mbobs::InputError("test protocol: no sensor " + r.plugin);
}

Protocol::Protocol(const std::string& model, const std::vector<SensorRequest>& sensors,
                   std::uint64_t seed, double duration, double dt) {
  truth = makeModel(model);
  mbobs::ModelErrors errors;
  errors.kinds = {mbobs::ModelErrors::Kind::gravity, mbobs::ModelErrors::Kind::initialPosition};
  errors.scale = 1.0;
  filterModel = truth->withErrors(errors);
  for (const auto& request : sensors) {
    truthSensors.add(makeSensor(request, *truth));
    filterSensors.add(makeSensor(request, *filterModel));
  }
  groundTruth = mbobs::simulateGroundTruth(*truth, *filterModel, duration, dt);
  measurements = mbobs::synthesizeMeasurements(truthSensors, groundTruth, seed);
  setup = mbobs::makeFilterSetup(*filterModel, filterSensors,
                                 Eigen::VectorXd::Ones(filterSensors.dimension()), dt,
                                 nlohmann::json::object());
}

mbobs::EstimationResult Protocol::run(const std::function<std::unique_ptr<mbobs::Filter>()>& make,
                                      const nlohmann::json& parameters, bool keepHistory,
                                      int repetitions) const {
  auto s = setup;
  s.parameters = parameters;
  mbobs::EstimationOptions options;
  options.keepHistory = keepHistory;
  options.timingRepetitions = repetitions;
  return mbobs::runEstimation(make, s, groundTruth, measurements, options);
}

std::string describe(const std::string& label, const mbobs::EstimationResult& r) {
  std::ostringstream s;
  s << label << ": RMSE z " << r.filter.meanPosition() << " zp " << r.filter.meanVelocity() << " zpp "
    << r.filter.meanAcceleration() << " | uncorrected z " << r.uncorrected.meanPosition() << " | "
    << r.microsecondsPerStep << " us/step | npd " << r.health.notPositiveDefinite << " nonconv "
    << r.health.nonConvergedIterations << " | NEES " << r.neesMean;
  if (r.diverged) s << " | DIVERGED at step " << r.divergedAtStep << ": " << r.message;
  return s.str();
}

bool tracks(const mbobs::EstimationResult& r) {
  return !r.diverged && r.filter.meanPosition() < 0.1 * r.uncorrected.meanPosition();
}

bool keepsTrack(const mbobs::EstimationResult& r) { return !r.diverged && r.filter.meanPosition() < 0.2; }

bool withinFactor2(double measured, double table) {
  return measured > 0.5 * table && measured < 2.0 * table;
}

bool sameHistory(const mbobs::EstimationResult& a, const mbobs::EstimationResult& b) {
  return a.q.rows() == b.q.rows() && (a.q.array() == b.q.array()).all() &&
         (a.qp.array() == b.qp.array()).all() && (a.qpp.array() == b.qpp.array()).all();
}

#ifdef HAVE_MBOBS_MODEL_FIVEBAR
mbobs::EstimationResult runOnBuggedFiveBar(const std::function<std::unique_ptr<mbobs::Filter>()>& make,
                                           const Protocol& protocol,
                                           const std::vector<SensorRequest>& requests) {
  mbobs::models::FiveBarParameters parameters;
  parameters.referencePhiqTimesQpQBug = true;
  const mbobs::models::FiveBar buggedTruth(parameters);
  mbobs::ModelErrors errors;
  errors.kinds = {mbobs::ModelErrors::Kind::gravity, mbobs::ModelErrors::Kind::initialPosition};
  const auto bugged = buggedTruth.withErrors(errors);
  mbobs::SensorSet sensors;
  for (const auto& request : requests) sensors.add(makeSensor(request, *bugged));
  const auto setup = mbobs::makeFilterSetup(*bugged, sensors, Eigen::VectorXd::Ones(sensors.dimension()),
                                            protocol.setup.dt, nlohmann::json::object());
  mbobs::EstimationOptions options;
  options.keepHistory = true;
  return mbobs::runEstimation(make, setup, protocol.groundTruth, protocol.measurements, options);
}
#endif

}  // namespace testing

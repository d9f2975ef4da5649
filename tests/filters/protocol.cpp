#include "protocol.hpp"

#include "mbobs/error.hpp"
#ifdef HAVE_MBOBS_MODEL_FOURBAR
#include "fourbar.hpp"
#endif
#ifdef HAVE_MBOBS_MODEL_FIVEBAR
#include "fivebar.hpp"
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
                                      const nlohmann::json& parameters, bool keepHistory) {
  auto s = setup;
  s.parameters = parameters;
  mbobs::EstimationOptions options;
  options.keepHistory = keepHistory;
  return mbobs::runEstimation(make, s, groundTruth, measurements, options);
}

}  // namespace testing

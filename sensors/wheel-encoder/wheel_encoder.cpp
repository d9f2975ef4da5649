#include "wheel_encoder.hpp"
#include "wheel_encoder_parameters.hpp"

#include <cmath>
#include <numbers>

#include "sensor_support.hpp"
#include "spatial_support.hpp"

namespace mbobs::sensors {

struct WheelEncoder::Setup {
  std::string name;
  int index = -1;
  int n = 0;
  int pulses = defaultPulsesPerRevolution;
  double sigma = 0.0;
  double period = defaultPeriod;
};

WheelEncoder::Setup WheelEncoder::readSetup(const Model& model, const nlohmann::json& parameters) {
  Setup s;
  s.name = sensorLabel(pluginName, parameters);
  const std::string location = sensorLocation(s.name);
  JsonReader reader(parameters, location);
  reader.declare(kWheelEncoderParameters);
  const std::string attach = spatial::readAttach(
      reader, "a coordinate of model '" + model.name() + "': " + coordinateList(model));
  s.pulses = reader.integer("pulses_per_revolution", defaultPulsesPerRevolution);
  if (s.pulses < 1 || s.pulses > maxPulsesPerRevolution)
    throw InputError(reader.locationOf("pulses_per_revolution") +
                     ": expected an integer from 1 to " + std::to_string(maxPulsesPerRevolution) +
                     ", got " + std::to_string(s.pulses));
  const double quantum = 2.0 * std::numbers::pi / s.pulses;
  s.sigma = reader.nonNegativeNumber("sigma", quantum / std::sqrt(12.0));
  s.period = reader.nonNegativeNumber("period_s", defaultPeriod);
  reader.finish();
  s.index = spatial::findCoordinateIndex(model, attach, location);
  s.n = model.coordinateCount();
  return s;
}

WheelEncoder::WheelEncoder(const Model& model, const nlohmann::json& parameters)
    : WheelEncoder(readSetup(model, parameters)) {}

WheelEncoder::WheelEncoder(Setup setup)
    : Sensor(Eigen::VectorXd::Constant(1, setup.sigma), setup.period),
      name_(std::move(setup.name)),
      index_(setup.index),
      n_(setup.n),
      pulses_(setup.pulses),
      quantum_(2.0 * std::numbers::pi / setup.pulses) {}

void WheelEncoder::measure(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp,
                           VectorRef y) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkOutputSize(name_, 1, y);
  y[0] = q[index_] - 0.5 * quantum_;  // the mean of the rounded-down count (header)
}

void WheelEncoder::jacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp,
                             MatrixRef hq, MatrixRef hqp, MatrixRef hqpp) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkJacobianShapes(name_, 1, n_, hq, hqp, hqpp);
  zeroJacobians(hq, hqp, hqpp);
  hq(0, index_) = 1.0;
}

void WheelEncoder::finishReading(VectorRef y,
                                 Eigen::Ref<Eigen::Array<bool, Eigen::Dynamic, 1>>) const {
  checkOutputSize(name_, 1, y);
  y[0] = std::floor((y[0] + 0.5 * quantum_) / quantum_) * quantum_;
}

}  // namespace mbobs::sensors

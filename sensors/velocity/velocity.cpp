#include "velocity.hpp"
#include "velocity_parameters.hpp"

#include "sensor_support.hpp"

namespace mbobs::sensors {

struct Velocity::Setup {
  std::string name;
  int index = -1;
  int n = 0;
  double sigma = 0.0;
  double period = 0.0;
};

Velocity::Setup Velocity::readSetup(const Model& model, const nlohmann::json& parameters) {
  Setup s;
  s.name = sensorLabel(pluginName, parameters);
  const std::string location = sensorLocation(s.name);
  JsonReader reader(parameters, location);
  reader.declare(kVelocityParameters);
  const auto common = readCommonParameters(
      reader, defaultSigma,
      "a coordinate (" + coordinateList(model) + ") or a body (" + bodyList(model) + ")");
  reader.finish();
  s.index = findCoordinate(model, common.attach, location);
  s.n = model.coordinateCount();
  s.sigma = common.sigma;
  s.period = common.periodSeconds;
  return s;
}

Velocity::Velocity(const Model& model, const nlohmann::json& parameters)
    : Velocity(readSetup(model, parameters)) {}

Velocity::Velocity(Setup setup)
    : Sensor(Eigen::VectorXd::Constant(1, setup.sigma), setup.period),
      name_(std::move(setup.name)),
      index_(setup.index),
      n_(setup.n) {}

void Velocity::measure(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp,
                      VectorRef y) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkOutputSize(name_, 1, y);
  y[0] = qp[index_];
}

void Velocity::jacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, MatrixRef hq,
                        MatrixRef hqp, MatrixRef hqpp) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkJacobianShapes(name_, 1, n_, hq, hqp, hqpp);
  zeroJacobians(hq, hqp, hqpp);
  hqp(0, index_) = 1.0;
}

}  // namespace mbobs::sensors

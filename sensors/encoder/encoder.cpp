#include "encoder.hpp"
#include "encoder_parameters.hpp"

#include "sensor_support.hpp"

namespace mbobs::sensors {

struct Encoder::Setup {
  std::string name;
  int index = -1;
  int n = 0;
  double sigma = 0.0;
  double period = 0.0;
};

Encoder::Setup Encoder::readSetup(const Model& model, const nlohmann::json& parameters) {
  Setup s;
  s.name = sensorLabel(pluginName, parameters);
  const std::string location = sensorLocation(s.name);
  JsonReader reader(parameters, location);
  reader.declare(kEncoderParameters);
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

Encoder::Encoder(const Model& model, const nlohmann::json& parameters)
    : Encoder(readSetup(model, parameters)) {}

Encoder::Encoder(Setup setup)
    : Sensor(Eigen::VectorXd::Constant(1, setup.sigma), setup.period),
      name_(std::move(setup.name)),
      index_(setup.index),
      n_(setup.n) {}

void Encoder::measure(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp,
                      VectorRef y) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkOutputSize(name_, 1, y);
  y[0] = q[index_];
}

void Encoder::jacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, MatrixRef hq,
                        MatrixRef hqp, MatrixRef hqpp) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkJacobianShapes(name_, 1, n_, hq, hqp, hqpp);
  zeroJacobians(hq, hqp, hqpp);
  hq(0, index_) = 1.0;
}

}  // namespace mbobs::sensors

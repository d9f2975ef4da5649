#include "gyroscope.hpp"
#include "gyroscope_parameters.hpp"

#include "sensor_support.hpp"

namespace mbobs::sensors {

struct Gyroscope::Setup {
  std::string name;
  PlanarSegment segment;
  int n = 0;
  double sigma = 0.0;
  double period = 0.0;
};

Gyroscope::Setup Gyroscope::readSetup(const Model& model, const nlohmann::json& parameters) {
  Setup s;
  s.name = sensorLabel(pluginName, parameters);
  const std::string location = sensorLocation(s.name);
  JsonReader reader(parameters, location);
  reader.declare(kGyroscopeParameters);
  const auto common = readCommonParameters(reader, defaultSigma, "a body of model '" + model.name() + "': " + bodyList(model));
  reader.finish();
  s.segment = PlanarSegment(findBody(model, common.attach, location));
  s.n = model.coordinateCount();
  s.segment.checkIndices(s.n, location);
  s.sigma = common.sigma;
  s.period = common.periodSeconds;
  return s;
}

Gyroscope::Gyroscope(const Model& model, const nlohmann::json& parameters)
    : Gyroscope(readSetup(model, parameters)) {}

Gyroscope::Gyroscope(Setup setup)
    : Sensor(Eigen::VectorXd::Constant(1, setup.sigma), setup.period),
      name_(std::move(setup.name)),
      segment_(setup.segment),
      n_(setup.n) {}

void Gyroscope::measure(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp,
                        VectorRef y) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkOutputSize(name_, 1, y);
  const Eigen::Vector2d d = segment_.difference(q);
  const double L2 = checkedSquaredLength(d, name_);
  y[0] = rotationRate(d, segment_.differenceRate(qp), L2);
}

void Gyroscope::jacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, MatrixRef hq,
                          MatrixRef hqp, MatrixRef hqpp) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkJacobianShapes(name_, 1, n_, hq, hqp, hqpp);
  const Eigen::Vector2d d = segment_.difference(q);
  writeJacobians(d, segment_.differenceRate(qp), checkedSquaredLength(d, name_), hq, hqp, hqpp);
}

void Gyroscope::measureWithJacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, VectorRef y,
                                     MatrixRef hq, MatrixRef hqp, MatrixRef hqpp) const {
  // The segment, its length and its rate once for h and both Jacobians.
  checkStateSizes(name_, n_, q, qp, qpp);
  checkOutputSize(name_, 1, y);
  checkJacobianShapes(name_, 1, n_, hq, hqp, hqpp);
  const Eigen::Vector2d d = segment_.difference(q);
  const double L2 = checkedSquaredLength(d, name_);
  const Eigen::Vector2d w = segment_.differenceRate(qp);
  y[0] = rotationRate(d, w, L2);
  writeJacobians(d, w, L2, hq, hqp, hqpp);
}

void Gyroscope::writeJacobians(const Eigen::Vector2d& d, const Eigen::Vector2d& w, double L2, MatrixRef hq,
                               MatrixRef hqp, MatrixRef hqpp) const {
  zeroJacobians(hq, hqp, hqpp);
  segment_.scatter(rotationRateGradientD(d, w, L2), hq);
  segment_.scatter(rotationRateGradientW(d, L2), hqp);
}

}  // namespace mbobs::sensors

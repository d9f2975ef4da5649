#include "angle.hpp"
#include "angle_parameters.hpp"

#include <cmath>
#include <numbers>

#include "sensor_support.hpp"

namespace mbobs::sensors {

struct Angle::Setup {
  std::string name;
  PlanarSegment segment;
  int n = 0;
  double sigma = 0.0;
  double period = 0.0;
};

Angle::Setup Angle::readSetup(const Model& model, const nlohmann::json& parameters) {
  Setup s;
  s.name = sensorLabel(pluginName, parameters);
  const std::string location = sensorLocation(s.name);
  JsonReader reader(parameters, location);
  reader.declare(kAngleParameters);
  const auto common = readCommonParameters(reader, defaultSigma, "a body of model '" + model.name() + "': " + bodyList(model));
  reader.finish();
  s.segment = PlanarSegment(findBody(model, common.attach, location));
  s.n = model.coordinateCount();
  s.segment.checkIndices(s.n, location);
  s.sigma = common.sigma;
  s.period = common.periodSeconds;
  return s;
}

Angle::Angle(const Model& model, const nlohmann::json& parameters)
    : Angle(readSetup(model, parameters)) {}

Angle::Angle(Setup setup)
    : Sensor(Eigen::VectorXd::Constant(1, setup.sigma), setup.period),
      name_(std::move(setup.name)),
      segment_(setup.segment),
      n_(setup.n) {}

void Angle::measure(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, VectorRef y) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkOutputSize(name_, 1, y);
  const Eigen::Vector2d d = segment_.difference(q);
  checkedSquaredLength(d, name_);
  const double angle = std::atan2(d.y(), d.x());  // in [−π, π]
  y[0] = angle <= -std::numbers::pi ? std::numbers::pi : angle;
}

void Angle::jacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, MatrixRef hq,
                      MatrixRef hqp, MatrixRef hqpp) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkJacobianShapes(name_, 1, n_, hq, hqp, hqpp);
  const Eigen::Vector2d d = segment_.difference(q);
  const double L2 = checkedSquaredLength(d, name_);
  zeroJacobians(hq, hqp, hqpp);
  segment_.scatter(perpendicular(d) / L2, hq);
}

}  // namespace mbobs::sensors

#include "accelerometer_3pt.hpp"

#include <cmath>

#include "accelerometer_3pt_parameters.hpp"
#include "sensor_support.hpp"

namespace mbobs::sensors {

namespace {

// ∂(a3·d/|d|)/∂d = (I − u1u1ᵀ)·a3/L.
Eigen::Vector2d exactGradient(const Eigen::Vector2d& u1, double L, const Eigen::Vector2d& a3) {
  return (a3 - a3.dot(u1) * u1) / L;
}

// The toolbox's: a3/L², which is the exact gradient only when a3 ⊥ u1 and L = 1.
Eigen::Vector2d referenceGradient(const Eigen::Vector2d&, double L, const Eigen::Vector2d& a3) {
  return a3 / (L * L);
}

PlanarPoint pointOf(const PlanarBody& body, const std::string& which, const std::string& location) {
  if (which == "first") return body.first;
  if (which == "second") return body.second;
  throw InputError(location + ": expected \"first\" or \"second\" (a point of body '" + body.name +
                   "'), got \"" + which + "\"");
}

PlanarBody bodyNamed(const Model& model, const std::string& name, const std::string& location) {
  try {
    return model.planarBody(name);
  } catch (const InputError& e) {
    throw InputError(location + ": " + e.what());
  }
}

}  // namespace

struct Accelerometer3pt::Setup {
  std::string name;
  PlanarSegment direction;
  PlanarPoint measured;
  int n = 0;
  double sigma = 0.0;
  double period = 0.0;
  bool referenceJacobian = false;
};

Accelerometer3pt::Setup Accelerometer3pt::readSetup(const Model& model, const nlohmann::json& parameters) {
  Setup s;
  s.name = sensorLabel(pluginName, parameters);
  const std::string location = sensorLocation(s.name);
  JsonReader reader(parameters, location);
  reader.declare(kAccelerometer3ptParameters);
  const auto common = readCommonParameters(
      reader, defaultSigma, "a body of model '" + model.name() + "': " + bodyList(model));
  const std::string pointBody = reader.string("point_body", common.attach);
  const std::string point = reader.string("point", "second");
  const std::string jacobian = reader.string("jacobian", "exact");
  reader.finish();
  if (jacobian != "exact" && jacobian != "reference")
    throw InputError(reader.locationOf("jacobian") + ": expected \"exact\" or \"reference\", got \"" + jacobian + "\"");
  s.direction = PlanarSegment(findBody(model, common.attach, location));
  const PlanarBody measuredBody = bodyNamed(model, pointBody, reader.locationOf("point_body"));
  s.measured = pointOf(measuredBody, point, reader.locationOf("point"));
  if (s.measured.fixed)
    throw InputError(reader.locationOf("point") + ": the " + point + " point of body '" + measuredBody.name +
                     "' is fixed to the ground (zero acceleration): expected a moving point");
  s.n = model.coordinateCount();
  s.direction.checkIndices(s.n, location);
  PlanarSegment{measuredBody}.checkIndices(s.n, location);
  s.sigma = common.sigma;
  s.period = common.periodSeconds;
  s.referenceJacobian = jacobian == "reference";
  return s;
}

Accelerometer3pt::Accelerometer3pt(const Model& model, const nlohmann::json& parameters)
    : Accelerometer3pt(readSetup(model, parameters)) {}

Accelerometer3pt::Accelerometer3pt(Setup setup)
    : Sensor(Eigen::VectorXd::Constant(1, setup.sigma), setup.period),
      name_(std::move(setup.name)),
      direction_(setup.direction),
      measured_(setup.measured),
      n_(setup.n),
      referenceJacobian_(setup.referenceJacobian),
      directionGradient_(setup.referenceJacobian ? &referenceGradient : &exactGradient) {}

void Accelerometer3pt::measure(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp,
                               VectorRef y) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkOutputSize(name_, 1, y);
  const Eigen::Vector2d d = direction_.difference(q);
  const double L = std::sqrt(checkedSquaredLength(d, name_));
  y[0] = pointRate(measured_, qpp).dot(d) / L;
}

void Accelerometer3pt::jacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp,
                                 MatrixRef hq, MatrixRef hqp, MatrixRef hqpp) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkJacobianShapes(name_, 1, n_, hq, hqp, hqpp);
  const Eigen::Vector2d d = direction_.difference(q);
  const double L = std::sqrt(checkedSquaredLength(d, name_));
  const Eigen::Vector2d u1 = d / L;
  const Eigen::Vector2d a3 = pointRate(measured_, qpp);
  zeroJacobians(hq, hqp, hqpp);
  direction_.scatter(directionGradient_(u1, L, a3), hq);
  addToPoint(measured_, u1, hqpp);
}

}  // namespace mbobs::sensors

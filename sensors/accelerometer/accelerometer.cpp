#include "accelerometer.hpp"
#include "accelerometer_parameters.hpp"

#include <cmath>

#include "sensor_support.hpp"

namespace mbobs::sensors {

struct Accelerometer::Setup {
  std::string name;
  PlanarSegment segment;
  int n = 0;
  double sigma = 0.0;
  double period = 0.0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double axisAngle = 0.0;
  Eigen::Vector2d gravity{0.0, -9.81};
};

Accelerometer::Setup Accelerometer::readSetup(const Model& model, const nlohmann::json& parameters) {
  Setup s;
  s.name = sensorLabel(pluginName, parameters);
  const std::string location = sensorLocation(s.name);
  JsonReader reader(parameters, location);
  reader.declare(kAccelerometerParameters);
  const auto common = readCommonParameters(
      reader, defaultSigma, "a body of model '" + model.name() + "': " + bodyList(model));
  const auto position = reader.numbers("position_m", {0.0, 0.0}, 2);
  s.axisAngle = reader.number("axis_angle_rad", 0.0);
  const auto gravity = reader.numbers("gravity_m_s2", {0.0, -9.81}, 2);
  reader.finish();
  s.segment = PlanarSegment(findBody(model, common.attach, location));
  s.n = model.coordinateCount();
  s.segment.checkIndices(s.n, location);
  s.sigma = common.sigma;
  s.period = common.periodSeconds;
  s.position = {position[0], position[1]};
  s.gravity = {gravity[0], gravity[1]};
  return s;
}

Accelerometer::Accelerometer(const Model& model, const nlohmann::json& parameters)
    : Accelerometer(readSetup(model, parameters)) {}

Accelerometer::Accelerometer(Setup setup)
    : Sensor(Eigen::VectorXd::Constant(1, setup.sigma), setup.period),
      name_(std::move(setup.name)),
      segment_(setup.segment),
      n_(setup.n),
      position_(setup.position),
      axisAngle_(setup.axisAngle),
      gravity_(setup.gravity),
      axis_(std::cos(setup.axisAngle), std::sin(setup.axisAngle)),
      radialGain_(position_.dot(axis_)),
      normalGain_(perpendicular(position_).dot(axis_)) {}

void Accelerometer::measure(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp,
                            VectorRef y) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkOutputSize(name_, 1, y);
  // The construction of the toolbox's mbeSensorAccelerometer, term by term.
  const Eigen::Vector2d d = segment_.difference(q);
  const double L2 = checkedSquaredLength(d, name_);
  const Eigen::Vector2d u1 = d / std::sqrt(L2);
  const Eigen::Vector2d u2 = perpendicular(u1);
  const double omega = rotationRate(d, segment_.differenceRate(qp), L2);
  const double alpha = rotationRate(d, segment_.differenceRate(qpp), L2);
  const Eigen::Vector2d rhoR = position_.x() * u1 + position_.y() * u2;  // ρ·r̂
  const Eigen::Vector2d rhoN = perpendicular(rhoR);                      // ρ·n̂
  const Eigen::Vector2d specificForce =
      pointRate(segment_.first, qpp) + alpha * rhoN - omega * omega * rhoR - gravity_;
  const Eigen::Vector2d e = axis_.x() * u1 + axis_.y() * u2;
  y[0] = specificForce.dot(e);
}

void Accelerometer::jacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp,
                              MatrixRef hq, MatrixRef hqp, MatrixRef hqpp) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkJacobianShapes(name_, 1, n_, hq, hqp, hqpp);
  // Because u1, u2 are orthonormal, ρr̂·e and ρn̂·e are the constants radialGain_ and
  // normalGain_, so h = (a1 − g_s)·e(d) + normalGain_·α(d, d̈) − radialGain_·ω(d, ḋ)², and
  // e(d) = E·u1 with E the rotation by β, ∂u1/∂d = (I − u1u1ᵀ)/L.
  const Eigen::Vector2d d = segment_.difference(q);
  const double L2 = checkedSquaredLength(d, name_);
  const double L = std::sqrt(L2);
  const Eigen::Vector2d u1 = d / L;
  const Eigen::Vector2d w = segment_.differenceRate(qp);
  const Eigen::Vector2d wa = segment_.differenceRate(qpp);
  const double omega = rotationRate(d, w, L2);
  const Eigen::Vector2d a1 = pointRate(segment_.first, qpp);

  // ∂[(a1 − g_s)·E·u1]/∂d = (I − u1u1ᵀ)·Eᵀ(a1 − g_s)/L, Eᵀv = cos β·v − sin β·v⊥.
  const Eigen::Vector2d f = a1 - gravity_;
  const Eigen::Vector2d s = axis_.x() * f - axis_.y() * perpendicular(f);
  const Eigen::Vector2d gradAxis = (s - s.dot(u1) * u1) / L;
  const Eigen::Vector2d gradD = gradAxis + normalGain_ * rotationRateGradientD(d, wa, L2) -
                                2.0 * radialGain_ * omega * rotationRateGradientD(d, w, L2);
  const Eigen::Vector2d gradW = rotationRateGradientW(d, L2);  // ∂ω/∂ḋ = ∂α/∂d̈

  zeroJacobians(hq, hqp, hqpp);
  segment_.scatter(gradD, hq);
  segment_.scatter(-2.0 * radialGain_ * omega * gradW, hqp);
  segment_.scatter(normalGain_ * gradW, hqpp);
  addToPoint(segment_.first, axis_.x() * u1 + axis_.y() * perpendicular(u1), hqpp);  // e
}

}  // namespace mbobs::sensors

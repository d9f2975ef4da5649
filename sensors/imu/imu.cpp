#include "imu.hpp"
#include "imu_parameters.hpp"

#include "sensor_support.hpp"

namespace mbobs::sensors {

using spatial::Axis;

namespace {
const std::vector<std::string>& groupNames() {
  static const std::vector<std::string> names{"acceleration", "angular_velocity"};
  return names;
}
}  // namespace

struct Imu::Setup {
  std::string name;
  SpatialBody body;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  int n = 0;
  bool acceleration = true;
  bool angularVelocity = true;
  double sigmaAcceleration = defaultSigmaAcceleration;
  double sigmaAngularVelocity = defaultSigmaAngularVelocity;
  double period = defaultPeriod;
  double gravity = defaultGravity;
  Eigen::Vector3d accelerometerBias = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyroscopeBias = Eigen::Vector3d::Zero();

  Eigen::VectorXd noiseStd() const {
    Eigen::VectorXd s((acceleration ? 3 : 0) + (angularVelocity ? 3 : 0));
    int k = 0;
    if (acceleration) {
      s.segment(k, 3).setConstant(sigmaAcceleration);
      k += 3;
    }
    if (angularVelocity) s.segment(k, 3).setConstant(sigmaAngularVelocity);
    return s;
  }
};

Imu::Setup Imu::readSetup(const Model& model, const nlohmann::json& parameters) {
  Setup s;
  s.name = sensorLabel(pluginName, parameters);
  const std::string location = sensorLocation(s.name);
  JsonReader reader(parameters, location);
  reader.declare(kImuParameters);
  const std::string attach = spatial::readBodyAttach(reader, model);
  const auto groups = spatial::readChannelGroups(reader, "channels", groupNames());
  s.acceleration = groups[0];
  s.angularVelocity = groups[1];
  std::vector<std::string> selected;
  for (std::size_t k = 0; k < groups.size(); ++k)
    if (groups[k]) selected.push_back(groupNames()[k]);
  const std::string list = spatial::joinNames(selected);

  // Keys of an unselected group would be ignored: refuse them, they are likely a mistake.
  for (const char* key : {"sigma_acceleration_m_s2", "accelerometer_bias_m_s2", "gravity_m_s2",
                          "position_m"})
    spatial::rejectIfUnselected(reader, key, s.acceleration, "acceleration", "channels", list);
  for (const char* key : {"sigma_angular_velocity_rad_s", "gyroscope_bias_rad_s"})
    spatial::rejectIfUnselected(reader, key, s.angularVelocity, "angular_velocity", "channels",
                                list);

  s.position = spatial::readVector3(reader, "position_m", Eigen::Vector3d::Zero());
  s.sigmaAcceleration =
      reader.nonNegativeNumber("sigma_acceleration_m_s2", defaultSigmaAcceleration);
  s.sigmaAngularVelocity =
      reader.nonNegativeNumber("sigma_angular_velocity_rad_s", defaultSigmaAngularVelocity);
  s.accelerometerBias =
      spatial::readVector3(reader, "accelerometer_bias_m_s2", Eigen::Vector3d::Zero());
  s.gyroscopeBias = spatial::readVector3(reader, "gyroscope_bias_rad_s", Eigen::Vector3d::Zero());
  s.gravity = reader.nonNegativeNumber("gravity_m_s2", defaultGravity);
  s.period = reader.nonNegativeNumber("period_s", defaultPeriod);
  reader.finish();
  s.body = spatial::findSpatialBody(model, attach, location);
  s.n = model.coordinateCount();
  return s;
}

Imu::Imu(const Model& model, const nlohmann::json& parameters)
    : Imu(readSetup(model, parameters)) {}

Imu::Imu(Setup setup)
    : Sensor(setup.noiseStd(), setup.period),
      name_(std::move(setup.name)),
      point_(setup.body, setup.position),
      n_(setup.n),
      hasAcceleration_(setup.acceleration),
      hasAngularVelocity_(setup.angularVelocity),
      dimension_((setup.acceleration ? 3 : 0) + (setup.angularVelocity ? 3 : 0)),
      gyroRow_(setup.acceleration ? 3 : 0),
      gravity_(0.0, 0.0, -setup.gravity),
      accelerometerBias_(setup.accelerometerBias),
      gyroscopeBias_(setup.gyroscopeBias) {}

std::string Imu::unit() const {
  if (!hasAngularVelocity_) return "m/s^2";
  if (!hasAcceleration_) return "rad/s";
  return "m/s^2, m/s^2, m/s^2, rad/s, rad/s, rad/s";
}

std::vector<std::string> Imu::channelNames() const {
  std::vector<std::string> names;
  for (const char* axis : {"x", "y", "z"})
    if (hasAcceleration_) names.push_back(std::string("acceleration_") + axis);
  for (const char* axis : {"x", "y", "z"})
    if (hasAngularVelocity_) names.push_back(std::string("angular_velocity_") + axis);
  return names;
}

void Imu::measure(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, VectorRef y) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkOutputSize(name_, dimension_, y);
  const Eigen::Vector3d u = point_.axis(q, Axis::u);
  const Eigen::Vector3d v = point_.axis(q, Axis::v);
  const Eigen::Vector3d w = point_.axis(q, Axis::w);
  if (hasAcceleration_) {
    const Eigen::Vector3d f = point_.position(qpp) - gravity_;  // r̈_P − g
    y[0] = u.dot(f) + accelerometerBias_.x();
    y[1] = v.dot(f) + accelerometerBias_.y();
    y[2] = w.dot(f) + accelerometerBias_.z();
  }
  if (hasAngularVelocity_) {
    y[gyroRow_] = point_.axis(qp, Axis::v).dot(w) + gyroscopeBias_.x();
    y[gyroRow_ + 1] = point_.axis(qp, Axis::w).dot(u) + gyroscopeBias_.y();
    y[gyroRow_ + 2] = point_.axis(qp, Axis::u).dot(v) + gyroscopeBias_.z();
  }
}

void Imu::jacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, MatrixRef hq,
                    MatrixRef hqp, MatrixRef hqpp) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkJacobianShapes(name_, dimension_, n_, hq, hqp, hqpp);
  zeroJacobians(hq, hqp, hqpp);
  if (hasAcceleration_) {
    const Eigen::Vector3d f = point_.position(qpp) - gravity_;
    for (const Axis a : {Axis::u, Axis::v, Axis::w}) {
      const int row = static_cast<int>(a);
      spatial::addBlock(hq, row, point_.axisIndex(a), f);      // ∂(e·f)/∂e = fᵀ
      point_.addGradient(point_.axis(q, a), hqpp, row);        // e·∂r̈_P/∂q̈
    }
  }
  if (hasAngularVelocity_) {
    const Eigen::Index r = gyroRow_;
    // ω_x = v̇·w, ω_y = ẇ·u, ω_z = u̇·v.
    spatial::addBlock(hq, r, point_.axisIndex(Axis::w), point_.axis(qp, Axis::v));
    spatial::addBlock(hqp, r, point_.axisIndex(Axis::v), point_.axis(q, Axis::w));
    spatial::addBlock(hq, r + 1, point_.axisIndex(Axis::u), point_.axis(qp, Axis::w));
    spatial::addBlock(hqp, r + 1, point_.axisIndex(Axis::w), point_.axis(q, Axis::u));
    spatial::addBlock(hq, r + 2, point_.axisIndex(Axis::v), point_.axis(qp, Axis::u));
    spatial::addBlock(hqp, r + 2, point_.axisIndex(Axis::u), point_.axis(q, Axis::v));
  }
}

}  // namespace mbobs::sensors

#include "body_velocity.hpp"
#include "body_velocity_parameters.hpp"

#include "sensor_support.hpp"

namespace mbobs::sensors {

using spatial::Axis;

namespace {
const std::vector<std::string>& axisNames() {
  static const std::vector<std::string> names{"x", "y", "z"};
  return names;
}

// One σ for every channel, or one per selected channel.
Eigen::VectorXd readSigmas(JsonReader& reader, std::size_t channels) {
  const std::string key = "sigma_velocity_m_s";
  Eigen::VectorXd sigma = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(channels), BodyVelocity::defaultSigma);
  if (!reader.has(key)) return sigma;
  if (reader.value(key).is_number()) {
    sigma.setConstant(reader.nonNegativeNumber(key, BodyVelocity::defaultSigma));
    return sigma;
  }
  if (!reader.value(key).is_array())
    throw InputError(reader.locationOf(key) + ": expected a number or one number per channel (" +
                     std::to_string(channels) + "), got " + reader.value(key).dump());
  const std::vector<double> given = reader.numbers(key, {}, channels);
  for (std::size_t k = 0; k < channels; ++k) {
    if (!(given[k] >= 0.0))
      throw InputError(reader.locationOf(key) + "/" + std::to_string(k) + ": expected a non-negative number, got " +
                       std::to_string(given[k]));
    sigma[static_cast<Eigen::Index>(k)] = given[k];
  }
  return sigma;
}
}  // namespace

struct BodyVelocity::Setup {
  std::string name;
  SpatialBody body;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  int n = 0;
  std::vector<Axis> axes;
  Eigen::VectorXd sigma;
  double period = defaultPeriod;
};

BodyVelocity::Setup BodyVelocity::readSetup(const Model& model, const nlohmann::json& parameters) {
  Setup s;
  s.name = sensorLabel(pluginName, parameters);
  const std::string location = sensorLocation(s.name);
  JsonReader reader(parameters, location);
  reader.declare(kBodyVelocityParameters);
  const std::string attach = spatial::readBodyAttach(reader, model);
  // Default: the longitudinal speed alone (the one a car's speed sensor gives).
  std::vector<bool> selected = {true, false, false};
  if (reader.has("channels")) selected = spatial::readChannelGroups(reader, "channels", axisNames());
  for (int k = 0; k < 3; ++k)
    if (selected[static_cast<std::size_t>(k)]) s.axes.push_back(static_cast<Axis>(k));
  s.offset = spatial::readVector3(reader, "offset_m", Eigen::Vector3d::Zero());
  s.sigma = readSigmas(reader, s.axes.size());
  s.period = reader.nonNegativeNumber("period_s", defaultPeriod);
  reader.finish();
  s.body = spatial::findSpatialBody(model, attach, location);
  s.n = model.coordinateCount();
  return s;
}

BodyVelocity::BodyVelocity(const Model& model, const nlohmann::json& parameters)
    : BodyVelocity(readSetup(model, parameters)) {}

BodyVelocity::BodyVelocity(Setup setup)
    : Sensor(setup.sigma, setup.period),
      name_(std::move(setup.name)),
      point_(setup.body, setup.offset),
      n_(setup.n),
      axes_(std::move(setup.axes)) {}

std::string BodyVelocity::unit() const {
  std::string out;
  for (std::size_t k = 0; k < axes_.size(); ++k) out += (k == 0 ? "m/s" : ", m/s");
  return out;
}

std::vector<std::string> BodyVelocity::channelNames() const {
  std::vector<std::string> names;
  for (const Axis a : axes_) names.push_back("velocity_" + axisNames()[static_cast<std::size_t>(a)]);
  return names;
}

void BodyVelocity::measure(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, VectorRef y) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkOutputSize(name_, dimension(), y);
  const Eigen::Vector3d velocity = point_.position(qp);  // ṙ_P
  for (std::size_t k = 0; k < axes_.size(); ++k)
    y[static_cast<Eigen::Index>(k)] = point_.axis(q, axes_[k]).dot(velocity);
}

void BodyVelocity::jacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, MatrixRef hq, MatrixRef hqp,
                             MatrixRef hqpp) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkJacobianShapes(name_, dimension(), n_, hq, hqp, hqpp);
  zeroJacobians(hq, hqp, hqpp);
  const Eigen::Vector3d velocity = point_.position(qp);
  for (std::size_t k = 0; k < axes_.size(); ++k) {
    const auto row = static_cast<Eigen::Index>(k);
    spatial::addBlock(hq, row, point_.axisIndex(axes_[k]), velocity);  // ∂(e·ṙ_P)/∂e = ṙ_Pᵀ
    point_.addGradient(point_.axis(q, axes_[k]), hqp, row);           // e·∂ṙ_P/∂q̇
  }
}

}  // namespace mbobs::sensors

#include "gps.hpp"
#include "gps_parameters.hpp"

#include <algorithm>
#include <cmath>

#include "sensor_support.hpp"

namespace mbobs::sensors {

namespace {
const std::vector<std::string>& groupNames() {
  static const std::vector<std::string> names{"position", "velocity", "course"};
  return names;
}
}  // namespace

struct Gps::Setup {
  std::string name;
  SpatialBody body;
  Eigen::Vector3d antenna = Eigen::Vector3d::Zero();
  int n = 0;
  bool position = true, velocity = true, course = true;
  double sigmaPosition = defaultSigmaPosition;
  double sigmaVelocity = defaultSigmaVelocity;
  double sigmaCourse = defaultSigmaCourse;
  double courseMinSpeed = defaultCourseMinSpeed;
  double period = defaultPeriod;
  spatial::OutageWindows outages;

  Eigen::VectorXd noiseStd() const {
    Eigen::VectorXd s((position ? 2 : 0) + (velocity ? 2 : 0) + (course ? 1 : 0));
    int k = 0;
    if (position) {
      s.segment(k, 2).setConstant(sigmaPosition);
      k += 2;
    }
    if (velocity) {
      s.segment(k, 2).setConstant(sigmaVelocity);
      k += 2;
    }
    if (course) s[k] = sigmaCourse;
    return s;
  }
};

Gps::Setup Gps::readSetup(const Model& model, const nlohmann::json& parameters) {
  Setup s;
  s.name = sensorLabel(pluginName, parameters);
  const std::string location = sensorLocation(s.name);
  JsonReader reader(parameters, location);
  reader.declare(kGpsParameters);
  const std::string attach = spatial::readBodyAttach(reader, model);
  const auto groups = spatial::readChannelGroups(reader, "channels", groupNames());
  s.position = groups[0];
  s.velocity = groups[1];
  s.course = groups[2];
  std::vector<std::string> selected;
  for (std::size_t k = 0; k < groups.size(); ++k)
    if (groups[k]) selected.push_back(groupNames()[k]);
  const std::string list = spatial::joinNames(selected);
  if (s.course && !s.velocity)
    throw InputError(reader.locationOf("channels") +
                     ": 'course' needs the 'velocity' channels (the course is withheld below "
                     "course_min_speed_m_s, judged from the velocity of the same reading); "
                     "selected: " + list);

  spatial::rejectIfUnselected(reader, "sigma_position_m", s.position, "position", "channels", list);
  spatial::rejectIfUnselected(reader, "sigma_velocity_m_s", s.velocity, "velocity", "channels",
                              list);
  for (const char* key : {"sigma_course_rad", "course_min_speed_m_s"})
    spatial::rejectIfUnselected(reader, key, s.course, "course", "channels", list);

  s.antenna = spatial::readVector3(reader, "antenna_m", Eigen::Vector3d::Zero());
  s.sigmaPosition = reader.nonNegativeNumber("sigma_position_m", defaultSigmaPosition);
  s.sigmaVelocity = reader.nonNegativeNumber("sigma_velocity_m_s", defaultSigmaVelocity);
  s.sigmaCourse = reader.nonNegativeNumber("sigma_course_rad", defaultSigmaCourse);
  s.courseMinSpeed = reader.nonNegativeNumber("course_min_speed_m_s", defaultCourseMinSpeed);
  s.period = reader.nonNegativeNumber("period_s", defaultPeriod);
  s.outages = spatial::OutageWindows::read(reader, "outages_s");
  reader.finish();
  s.body = spatial::findSpatialBody(model, attach, location);
  s.n = model.coordinateCount();
  return s;
}

Gps::Gps(const Model& model, const nlohmann::json& parameters)
    : Gps(readSetup(model, parameters)) {}

Gps::Gps(Setup setup)
    : Sensor(setup.noiseStd(), setup.period),
      name_(std::move(setup.name)),
      point_(setup.body, setup.antenna),
      n_(setup.n),
      positionRow_(setup.position ? 0 : -1),
      velocityRow_(setup.velocity ? (setup.position ? 2 : 0) : -1),
      courseRow_(setup.course ? (setup.position ? 2 : 0) + 2 : -1),
      dimension_((setup.position ? 2 : 0) + (setup.velocity ? 2 : 0) + (setup.course ? 1 : 0)),
      courseMinSpeed_(setup.courseMinSpeed),
      outages_(std::move(setup.outages)) {}

std::string Gps::unit() const {
  const bool p = positionRow_ >= 0, v = velocityRow_ >= 0, c = courseRow_ >= 0;
  if (p && !v) return "m";
  if (v && !p && !c) return "m/s";
  std::string out;
  const auto add = [&](const char* unit) { out += (out.empty() ? "" : ", ") + std::string(unit); };
  for (int i = 0; p && i < 2; ++i) add("m");
  for (int i = 0; v && i < 2; ++i) add("m/s");
  if (c) add("rad");
  return out;
}

std::vector<std::string> Gps::channelNames() const {
  std::vector<std::string> names;
  if (positionRow_ >= 0) names.insert(names.end(), {"position_east", "position_north"});
  if (velocityRow_ >= 0) names.insert(names.end(), {"velocity_east", "velocity_north"});
  if (courseRow_ >= 0) names.emplace_back("course");
  return names;
}

void Gps::measure(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, VectorRef y) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkOutputSize(name_, dimension_, y);
  if (positionRow_ >= 0) {
    const Eigen::Vector3d r = point_.position(q);
    y[positionRow_] = r.x();
    y[positionRow_ + 1] = r.y();
  }
  if (velocityRow_ >= 0) {
    const Eigen::Vector3d v = point_.position(qp);
    y[velocityRow_] = v.x();
    y[velocityRow_ + 1] = v.y();
    if (courseRow_ >= 0) y[courseRow_] = std::atan2(v.y(), v.x());
  }
}

void Gps::jacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, MatrixRef hq,
                    MatrixRef hqp, MatrixRef hqpp) const {
  checkStateSizes(name_, n_, q, qp, qpp);
  checkJacobianShapes(name_, dimension_, n_, hq, hqp, hqpp);
  zeroJacobians(hq, hqp, hqpp);
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY();
  if (positionRow_ >= 0) {
    point_.addGradient(ex, hq, positionRow_);
    point_.addGradient(ey, hq, positionRow_ + 1);
  }
  if (velocityRow_ >= 0) {
    point_.addGradient(ex, hqp, velocityRow_);
    point_.addGradient(ey, hqp, velocityRow_ + 1);
  }
  if (courseRow_ >= 0) {
    const Eigen::Vector3d v = point_.position(qp);
    const double s2 = std::max(v.x() * v.x() + v.y() * v.y(), courseSpeedFloor * courseSpeedFloor);
    point_.addGradient(Eigen::Vector3d(-v.y() / s2, v.x() / s2, 0.0), hqp, courseRow_);
  }
}

void Gps::finishReading(VectorRef y,
                        Eigen::Ref<Eigen::Array<bool, Eigen::Dynamic, 1>> available) const {
  checkOutputSize(name_, dimension_, y);
  if (available.size() != dimension_)
    throw Error(name_ + ": expected an availability of size " + std::to_string(dimension_) +
                ", got " + std::to_string(available.size()));
  if (courseRow_ < 0) return;
  const double vx = y[velocityRow_], vy = y[velocityRow_ + 1];
  const double speed = std::hypot(vx, vy);
  const bool velocityRead = available[velocityRow_] && available[velocityRow_ + 1];
  // !(speed >= threshold) also withholds the course when the speed is NaN.
  if (!velocityRead || !(speed >= courseMinSpeed_)) available[courseRow_] = false;
  y[courseRow_] = spatial::wrapAngle(y[courseRow_]);
}

void Gps::innovation(ConstVectorRef measured, ConstVectorRef predicted, VectorRef nu) const {
  if (measured.size() != dimension_ || predicted.size() != dimension_ || nu.size() != dimension_)
    throw Error(name_ + ": expected innovation arguments of size " + std::to_string(dimension_) +
                ", got " + std::to_string(measured.size()) + ", " +
                std::to_string(predicted.size()) + ", " + std::to_string(nu.size()));
  nu = measured - predicted;
  if (courseRow_ >= 0) nu[courseRow_] = spatial::wrapAngle(nu[courseRow_]);
}

}  // namespace mbobs::sensors

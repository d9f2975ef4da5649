#include "heading_velocity.hpp"

#include <algorithm>
#include <cmath>

#include "dof_names.hpp"
#include "mbobs/error.hpp"

namespace mbobs::filters {

void HeadingVelocity::read(const nlohmann::json& value, const std::string& location, const Model& model,
                           const std::vector<int>& estimated) {
  const std::string expected =
      ": expected {\"angle\": DOF name, \"velocity\": [DOF name, DOF name]}";
  if (!value.is_object()) throw InputError(location + expected);
  for (auto it = value.begin(); it != value.end(); ++it)
    if (it.key() != "angle" && it.key() != "velocity")
      throw InputError(location + "/" + it.key() + ": unknown key" + expected);
  if (!value.contains("angle") || !value["angle"].is_string())
    throw InputError(location + "/angle: expected a DOF name (string)");
  if (!value.contains("velocity") || !value["velocity"].is_array() || value["velocity"].size() != 2 ||
      !value["velocity"][0].is_string() || !value["velocity"][1].is_string())
    throw InputError(location + "/velocity: expected two DOF names, e.g. [\"x\", \"y\"]");
  const auto dofOf = [&](const nlohmann::json& name, const std::string& path, int& state) {
    const std::string text = name.get<std::string>();
    const int j = dofPosition(model, text, location + path);
    const auto s = std::find(estimated.begin(), estimated.end(), j);
    if (s == estimated.end())
      throw InputError(location + path + ": '" + text + "' is not an estimated DOF of model '" + model.name() +
                       "' (a DOF not in excluded_dofs)");
    state = static_cast<int>(s - estimated.begin());
    return j;
  };
  angle_ = dofOf(value["angle"], "/angle", sAngle_);
  vx_ = dofOf(value["velocity"][0], "/velocity/0", sVx_);
  vy_ = dofOf(value["velocity"][1], "/velocity/1", sVy_);
  if (angle_ == vx_ || angle_ == vy_ || vx_ == vy_)
    throw InputError(location + ": the angle and the two velocity DOFs must be three different DOFs");
  resolved_ = {{"angle", value["angle"]}, {"velocity", value["velocity"]}};
}

void HeadingVelocity::predict(Eigen::MatrixXd& P, const State& state, const std::vector<int>& independent,
                              double dt) const {
  const double vx = state.qp[independent[static_cast<std::size_t>(vx_)]];
  const double vy = state.qp[independent[static_cast<std::size_t>(vy_)]];
  const double ex = -dt * vy, ey = dt * vx;
  P.row(sVx_) += ex * P.row(sAngle_);
  P.row(sVy_) += ey * P.row(sAngle_);
  P.col(sVx_) += ex * P.col(sAngle_);
  P.col(sVy_) += ey * P.col(sAngle_);
}

void HeadingVelocity::addToJacobian(Eigen::MatrixXd& H, int f, const State& state,
                                    const std::vector<int>& independent) const {
  const double vx = state.qp[independent[static_cast<std::size_t>(vx_)]];
  const double vy = state.qp[independent[static_cast<std::size_t>(vy_)]];
  H.col(angle_) += H.col(f + vy_) * vx - H.col(f + vx_) * vy;
}

void HeadingVelocity::turnVelocity(const Eigen::VectorXd& dxFull, Eigen::VectorXd& zp) const {
  const double angle = dxFull[angle_], c = std::cos(angle), s = std::sin(angle);
  const double vx = zp[vx_], vy = zp[vy_];
  zp[vx_] = c * vx - s * vy;
  zp[vy_] = s * vx + c * vy;
}

}  // namespace mbobs::filters

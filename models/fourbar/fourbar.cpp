#include "fourbar.hpp"

#include <cmath>
#include <numbers>

#include "mbobs/json_reader.hpp"
#include "fourbar_parameters.hpp"

namespace mbobs::models {

FourBarParameters FourBarParameters::fromJson(const nlohmann::json& j) {
  FourBarParameters p;
  JsonReader r(j, "fourbar parameters");
  r.declare(kFourBarParameters);
  const auto a = r.numbers("fixed_point_A_m", {p.fixedA.x(), p.fixedA.y()}, 2);
  const auto b = r.numbers("fixed_point_B_m", {p.fixedB.x(), p.fixedB.y()}, 2);
  p.fixedA = {a[0], a[1]};
  p.fixedB = {b[0], b[1]};
  const auto lengths = r.numbers("bar_lengths_m", {p.crankLength, p.couplerLength, p.rockerLength}, 3);
  const auto masses = r.numbers("bar_masses_kg", {p.crankMass, p.couplerMass, p.rockerMass}, 3);
  for (int i = 0; i < 3; ++i) {
    if (!(lengths[static_cast<std::size_t>(i)] > 0.0))
      throw InputError(r.locationOf("bar_lengths_m") + ": expected positive lengths");
    if (!(masses[static_cast<std::size_t>(i)] > 0.0))
      throw InputError(r.locationOf("bar_masses_kg") + ": expected positive masses");
  }
  p.crankLength = lengths[0];
  p.couplerLength = lengths[1];
  p.rockerLength = lengths[2];
  p.crankMass = masses[0];
  p.couplerMass = masses[1];
  p.rockerMass = masses[2];
  p.gravity = r.number("gravity_m_s2", p.gravity);
  p.damping = r.nonNegativeNumber("crank_damping_N_m_s_rad", p.damping);
  p.constantTorque = r.number("constant_torque_N_m", p.constantTorque);
  p.initialAngle = r.number("initial_angle_rad", p.initialAngle);
  p.initialAngularVelocity = r.number("initial_angular_velocity_rad_s", p.initialAngularVelocity);
  const auto guess = r.numbers("initial_point_guess_m",
                               {p.initialPointGuess[0], p.initialPointGuess[1],
                                p.initialPointGuess[2], p.initialPointGuess[3]}, 4);
  p.initialPointGuess = {guess[0], guess[1], guess[2], guess[3]};
  r.finish();
  return p;
}

nlohmann::json FourBarParameters::toJson() const {
  return {{"fixed_point_A_m", {fixedA.x(), fixedA.y()}},
          {"fixed_point_B_m", {fixedB.x(), fixedB.y()}},
          {"bar_lengths_m", {crankLength, couplerLength, rockerLength}},
          {"bar_masses_kg", {crankMass, couplerMass, rockerMass}},
          {"gravity_m_s2", gravity},
          {"crank_damping_N_m_s_rad", damping},
          {"constant_torque_N_m", constantTorque},
          {"initial_angle_rad", initialAngle},
          {"initial_angular_velocity_rad_s", initialAngularVelocity},
          {"initial_point_guess_m",
           {initialPointGuess[0], initialPointGuess[1], initialPointGuess[2], initialPointGuess[3]}}};
}

FourBar::FourBar(FourBarParameters parameters) : parameters_(std::move(parameters)) {
  setDependentIndices();
  // Uniform slender rods (inertia m·L²/3 about an end) in natural coordinates: a moving end
  // of a bar pinned to the ground gets m/3·I; a bar between two moving points gets
  // m/6·[2I I; I 2I]. The angle θ carries no mass.
  const auto& p = parameters_;
  mass_.setZero();
  const double p1 = p.crankMass / 3.0 + p.couplerMass / 3.0;
  const double p2 = p.couplerMass / 3.0 + p.rockerMass / 3.0;
  const double coupling = p.couplerMass / 6.0;
  mass_(0, 0) = mass_(1, 1) = p1;
  mass_(2, 2) = mass_(3, 3) = p2;
  mass_(0, 2) = mass_(2, 0) = mass_(1, 3) = mass_(3, 1) = coupling;
}

bool FourBar::usesYBranch(double theta) { return std::abs(std::sin(theta)) < 0.7; }

std::vector<std::string> FourBar::coordinateNames() const { return {"x1", "y1", "x2", "y2", "theta"}; }

Eigen::VectorXd FourBar::initialPositionGuess() const {
  Eigen::VectorXd q(5);
  q << parameters_.initialPointGuess, parameters_.initialAngle;
  return q;
}

Eigen::VectorXd FourBar::initialIndependentVelocity() const {
  return Eigen::VectorXd::Constant(1, parameters_.initialAngularVelocity);
}

void FourBar::massMatrix(ConstVectorRef, MatrixRef M) const { M = mass_; }

void FourBar::constraints(ConstVectorRef q, VectorRef phi) const {
  const auto& p = parameters_;
  const double x1 = q[0], y1 = q[1], x2 = q[2], y2 = q[3], th = q[4];
  phi[0] = (x1 - p.fixedA.x()) * (x1 - p.fixedA.x()) + (y1 - p.fixedA.y()) * (y1 - p.fixedA.y()) -
           p.crankLength * p.crankLength;
  phi[1] = (x2 - x1) * (x2 - x1) + (y2 - y1) * (y2 - y1) - p.couplerLength * p.couplerLength;
  phi[2] = (x2 - p.fixedB.x()) * (x2 - p.fixedB.x()) + (y2 - p.fixedB.y()) * (y2 - p.fixedB.y()) -
           p.rockerLength * p.rockerLength;
  phi[3] = usesYBranch(th) ? y1 - p.fixedA.y() - p.crankLength * std::sin(th)
                           : x1 - p.fixedA.x() - p.crankLength * std::cos(th);
}

void FourBar::constraintJacobian(ConstVectorRef q, MatrixRef J) const {
  const auto& p = parameters_;
  const double x1 = q[0], y1 = q[1], x2 = q[2], y2 = q[3], th = q[4];
  J.setZero();
  J(0, 0) = 2.0 * (x1 - p.fixedA.x());
  J(0, 1) = 2.0 * (y1 - p.fixedA.y());
  J(1, 0) = 2.0 * (x1 - x2);
  J(1, 1) = 2.0 * (y1 - y2);
  J(1, 2) = -2.0 * (x1 - x2);
  J(1, 3) = -2.0 * (y1 - y2);
  J(2, 2) = 2.0 * (x2 - p.fixedB.x());
  J(2, 3) = 2.0 * (y2 - p.fixedB.y());
  if (usesYBranch(th)) {
    J(3, 1) = 1.0;
    J(3, 4) = -p.crankLength * std::cos(th);
  } else {
    J(3, 0) = 1.0;
    J(3, 4) = p.crankLength * std::sin(th);
  }
}

void FourBar::constraintJacobianDot(ConstVectorRef q, ConstVectorRef v, MatrixRef out) const {
  const double th = q[4];
  out.setZero();
  out(0, 0) = 2.0 * v[0];
  out(0, 1) = 2.0 * v[1];
  out(1, 0) = 2.0 * (v[0] - v[2]);
  out(1, 1) = 2.0 * (v[1] - v[3]);
  out(1, 2) = -2.0 * (v[0] - v[2]);
  out(1, 3) = -2.0 * (v[1] - v[3]);
  out(2, 2) = 2.0 * v[2];
  out(2, 3) = 2.0 * v[3];
  out(3, 4) = parameters_.crankLength * (usesYBranch(th) ? std::sin(th) : std::cos(th)) * v[4];
}

void FourBar::constraintJacobianDotTimesVelocity(ConstVectorRef q, ConstVectorRef qp,
                                                 VectorRef out) const {
  const double th = q[4];
  const double dx12 = qp[0] - qp[2], dy12 = qp[1] - qp[3];
  out[0] = 2.0 * (qp[0] * qp[0] + qp[1] * qp[1]);
  out[1] = 2.0 * (dx12 * dx12 + dy12 * dy12);
  out[2] = 2.0 * (qp[2] * qp[2] + qp[3] * qp[3]);
  out[3] = parameters_.crankLength * qp[4] * qp[4] * (usesYBranch(th) ? std::sin(th) : std::cos(th));
}

void FourBar::velocityTermJacobian(ConstVectorRef q, ConstVectorRef qp, MatrixRef out) const {
  const double th = q[4];
  out.setZero();
  out(3, 4) = parameters_.crankLength * qp[4] * qp[4] *
              (usesYBranch(th) ? std::cos(th) : -std::sin(th));
}

void FourBar::forces(ConstVectorRef, ConstVectorRef qp, double, VectorRef Q) const {
  const auto& p = parameters_;
  Q.setZero();
  Q[1] = 0.5 * p.gravity * (p.crankMass + p.couplerMass);
  Q[3] = 0.5 * p.gravity * (p.couplerMass + p.rockerMass);
  Q[4] = -p.damping * qp[4] + p.constantTorque;
}

void FourBar::forceJacobians(ConstVectorRef, ConstVectorRef, double, MatrixRef K, MatrixRef C) const {
  K.setZero();
  C.setZero();
  C(4, 4) = parameters_.damping;
}

double FourBar::potentialEnergy(ConstVectorRef q) const {
  const auto& p = parameters_;
  return -0.5 * p.gravity *
         (p.crankMass * (q[1] + p.fixedA.y()) + p.couplerMass * (q[1] + q[3]) +
          p.rockerMass * (q[3] + p.fixedB.y()));
}

std::vector<PlanarBody> FourBar::planarBodies() const {
  PlanarPoint a{true, -1, -1, parameters_.fixedA};
  PlanarPoint b{true, -1, -1, parameters_.fixedB};
  PlanarPoint p1{false, 0, 1, Eigen::Vector2d::Zero()};
  PlanarPoint p2{false, 2, 3, Eigen::Vector2d::Zero()};
  return {{"crank", a, p1, 4}, {"coupler", p1, p2, -1}, {"rocker", p2, b, -1}};
}

std::unique_ptr<Model> FourBar::withErrors(const ModelErrors& errors) const {
  FourBarParameters p = parameters_;
  const double s = errors.scale;
  using Kind = ModelErrors::Kind;
  if (errors.has(Kind::gravity)) p.gravity += 1.0 * s;
  if (errors.has(Kind::initialPosition)) p.initialAngle += s * std::numbers::pi / 16.0;
  if (errors.has(Kind::initialVelocity)) p.initialAngularVelocity += 10.0 * s;
  if (errors.has(Kind::dampingRemoved)) p.damping -= s * p.damping;
  if (errors.has(Kind::dampingAdded)) p.damping += 10.0 * s;
  if (errors.has(Kind::barLength)) p.crankLength *= (100.0 + s) / 100.0;
  if (errors.has(Kind::mass)) p.crankMass *= (100.0 + 10.0 * s) / 100.0;
  if (errors.has(Kind::constantTorque)) p.constantTorque = 0.0;
  return std::make_unique<FourBar>(p);
}

}  // namespace mbobs::models

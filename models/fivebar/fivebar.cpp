#include "fivebar.hpp"

#include <cmath>
#include <numbers>

#include "mbobs/json_reader.hpp"
#include "fivebar_parameters.hpp"

namespace mbobs::models {

namespace {
std::vector<double> toStd(const Eigen::Ref<const Eigen::VectorXd>& v) {
  return {v.data(), v.data() + v.size()};
}
template <int N>
Eigen::Matrix<double, N, 1> fromStd(const std::vector<double>& v) {
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) out[i] = v[static_cast<std::size_t>(i)];
  return out;
}
}  // namespace

FiveBarParameters FiveBarParameters::fromJson(const nlohmann::json& j) {
  FiveBarParameters p;
  JsonReader r(j, "fivebar parameters");
  r.declare(kFiveBarParameters);
  p.fixedA = fromStd<2>(r.numbers("fixed_point_A_m", toStd(p.fixedA), 2));
  p.fixedB = fromStd<2>(r.numbers("fixed_point_B_m", toStd(p.fixedB), 2));
  p.lengths = fromStd<4>(r.numbers("bar_lengths_m", toStd(p.lengths), 4));
  p.masses = fromStd<4>(r.numbers("bar_masses_kg", toStd(p.masses), 4));
  for (int i = 0; i < 4; ++i) {
    if (!(p.lengths[i] > 0.0) || !std::isfinite(p.lengths[i]))
      throw InputError(r.locationOf("bar_lengths_m") + ": expected positive lengths");
    if (!(p.masses[i] > 0.0) || !std::isfinite(p.masses[i]))
      throw InputError(r.locationOf("bar_masses_kg") + ": expected positive masses");
  }
  p.gravity = r.number("gravity_m_s2", p.gravity);
  p.constantTorque = fromStd<2>(r.numbers("constant_torque_N_m", toStd(p.constantTorque), 2));
  p.initialAngles = fromStd<2>(r.numbers("initial_angles_rad", toStd(p.initialAngles), 2));
  p.initialAngularVelocities = fromStd<2>(
      r.numbers("initial_angular_velocities_rad_s", toStd(p.initialAngularVelocities), 2));
  p.initialPointGuess =
      fromStd<6>(r.numbers("initial_point_guess_m", toStd(p.initialPointGuess), 6));
  p.referencePhiqTimesQpQBug =
      r.boolean("reference_phiq_times_qp_q_bug", p.referencePhiqTimesQpQBug);
  r.finish();
  return p;
}

nlohmann::json FiveBarParameters::toJson() const {
  return {{"fixed_point_A_m", toStd(fixedA)},
          {"fixed_point_B_m", toStd(fixedB)},
          {"bar_lengths_m", toStd(lengths)},
          {"bar_masses_kg", toStd(masses)},
          {"gravity_m_s2", gravity},
          {"constant_torque_N_m", toStd(constantTorque)},
          {"initial_angles_rad", toStd(initialAngles)},
          {"initial_angular_velocities_rad_s", toStd(initialAngularVelocities)},
          {"initial_point_guess_m", toStd(initialPointGuess)},
          {"reference_phiq_times_qp_q_bug", referencePhiqTimesQpQBug}};
}

FiveBar::FiveBar(FiveBarParameters parameters) : parameters_(std::move(parameters)) {
  setDependentIndices();
  // Uniform slender rods in natural coordinates: the moving end of a bar pinned to the ground
  // gets m/3·I₂; a bar between two moving points gets m/6·[2I₂ I₂; I₂ 2I₂]. The angles carry
  // no mass.
  const auto& m = parameters_.masses;
  mass_.setZero();
  const double diagonal[3] = {m[0] / 3.0 + m[1] / 3.0, m[1] / 3.0 + m[2] / 3.0,
                              m[2] / 3.0 + m[3] / 3.0};
  const double coupling[2] = {m[1] / 6.0, m[2] / 6.0};
  for (int point = 0; point < 3; ++point)
    mass_.block<2, 2>(2 * point, 2 * point) = diagonal[point] * Eigen::Matrix2d::Identity();
  for (int bar = 0; bar < 2; ++bar) {
    mass_.block<2, 2>(2 * bar, 2 * bar + 2) = coupling[bar] * Eigen::Matrix2d::Identity();
    mass_.block<2, 2>(2 * bar + 2, 2 * bar) = coupling[bar] * Eigen::Matrix2d::Identity();
  }
}

bool FiveBar::usesXBranch(double angle) { return std::abs(std::sin(angle)) > 0.7; }

std::vector<std::string> FiveBar::coordinateNames() const {
  return {"x1", "y1", "x2", "y2", "x3", "y3", "theta1", "theta2"};
}

Eigen::VectorXd FiveBar::initialPositionGuess() const {
  Eigen::VectorXd q(8);
  q << parameters_.initialPointGuess, parameters_.initialAngles;
  return q;
}

Eigen::VectorXd FiveBar::initialIndependentVelocity() const {
  return parameters_.initialAngularVelocities;
}

void FiveBar::massMatrix(ConstVectorRef, MatrixRef M) const { M = mass_; }

void FiveBar::constraints(ConstVectorRef q, VectorRef phi) const {
  const auto& p = parameters_;
  const Eigen::Vector2d p1 = q.segment<2>(0), p2 = q.segment<2>(2), p3 = q.segment<2>(4);
  const double t1 = q[6], t2 = q[7];
  phi[0] = (p1 - p.fixedA).squaredNorm() - p.lengths[0] * p.lengths[0];
  phi[1] = (p1 - p2).squaredNorm() - p.lengths[1] * p.lengths[1];
  phi[2] = (p2 - p3).squaredNorm() - p.lengths[2] * p.lengths[2];
  phi[3] = (p3 - p.fixedB).squaredNorm() - p.lengths[3] * p.lengths[3];
  phi[4] = usesXBranch(t1) ? p1.x() - p.fixedA.x() - p.lengths[0] * std::cos(t1)
                           : p1.y() - p.fixedA.y() - p.lengths[0] * std::sin(t1);
  phi[5] = usesXBranch(t2) ? p3.x() - p.fixedB.x() - p.lengths[3] * std::cos(t2)
                           : p3.y() - p.fixedB.y() - p.lengths[3] * std::sin(t2);
}

void FiveBar::constraintJacobian(ConstVectorRef q, MatrixRef J) const {
  const auto& p = parameters_;
  const Eigen::Vector2d p1 = q.segment<2>(0), p2 = q.segment<2>(2), p3 = q.segment<2>(4);
  const double t1 = q[6], t2 = q[7];
  J.setZero();
  J.block<1, 2>(0, 0) = 2.0 * (p1 - p.fixedA).transpose();
  J.block<1, 2>(1, 0) = 2.0 * (p1 - p2).transpose();
  J.block<1, 2>(1, 2) = -2.0 * (p1 - p2).transpose();
  J.block<1, 2>(2, 2) = 2.0 * (p2 - p3).transpose();
  J.block<1, 2>(2, 4) = -2.0 * (p2 - p3).transpose();
  J.block<1, 2>(3, 4) = 2.0 * (p3 - p.fixedB).transpose();
  if (usesXBranch(t1)) {
    J(4, 0) = 1.0;
    J(4, 6) = p.lengths[0] * std::sin(t1);
  } else {
    J(4, 1) = 1.0;
    J(4, 6) = -p.lengths[0] * std::cos(t1);
  }
  if (usesXBranch(t2)) {
    J(5, 4) = 1.0;
    J(5, 7) = p.lengths[3] * std::sin(t2);
  } else {
    J(5, 5) = 1.0;
    J(5, 7) = -p.lengths[3] * std::cos(t2);
  }
}

void FiveBar::constraintJacobianDot(ConstVectorRef q, ConstVectorRef v, MatrixRef out) const {
  const auto& p = parameters_;
  const Eigen::Vector2d v1 = v.segment<2>(0), v2 = v.segment<2>(2), v3 = v.segment<2>(4);
  const double t1 = q[6], t2 = q[7];
  out.setZero();
  out.block<1, 2>(0, 0) = 2.0 * v1.transpose();
  out.block<1, 2>(1, 0) = 2.0 * (v1 - v2).transpose();
  out.block<1, 2>(1, 2) = -2.0 * (v1 - v2).transpose();
  out.block<1, 2>(2, 2) = 2.0 * (v2 - v3).transpose();
  out.block<1, 2>(2, 4) = -2.0 * (v2 - v3).transpose();
  out.block<1, 2>(3, 4) = 2.0 * v3.transpose();
  out(4, 6) = p.lengths[0] * (usesXBranch(t1) ? std::cos(t1) : std::sin(t1)) * v[6];
  out(5, 7) = p.lengths[3] * (usesXBranch(t2) ? std::cos(t2) : std::sin(t2)) * v[7];
}

void FiveBar::constraintJacobianDotTimesVelocity(ConstVectorRef q, ConstVectorRef qp,
                                                 VectorRef out) const {
  const auto& p = parameters_;
  const Eigen::Vector2d v1 = qp.segment<2>(0), v2 = qp.segment<2>(2), v3 = qp.segment<2>(4);
  const double t1 = q[6], t2 = q[7];
  out[0] = 2.0 * v1.squaredNorm();
  out[1] = 2.0 * (v1 - v2).squaredNorm();
  out[2] = 2.0 * (v2 - v3).squaredNorm();
  out[3] = 2.0 * v3.squaredNorm();
  out[4] = p.lengths[0] * qp[6] * qp[6] * (usesXBranch(t1) ? std::cos(t1) : std::sin(t1));
  out[5] = p.lengths[3] * qp[7] * qp[7] * (usesXBranch(t2) ? std::cos(t2) : std::sin(t2));
}

void FiveBar::velocityTermJacobian(ConstVectorRef q, ConstVectorRef qp, MatrixRef out) const {
  const auto& p = parameters_;
  const double t1 = q[6], t2 = q[7];
  out.setZero();
  out(4, 6) = p.lengths[0] * qp[6] * qp[6] * (usesXBranch(t1) ? -std::sin(t1) : std::cos(t1));
  out(5, 7) = p.lengths[3] * qp[7] * qp[7] * (usesXBranch(t2) ? -std::sin(t2) : std::cos(t2));
}

void FiveBar::constraintVelocityJacobian(ConstVectorRef q, ConstVectorRef qp, MatrixRef out) const {
  constraintJacobianDot(q, qp, out);
  if (!parameters_.referencePhiqTimesQpQBug) return;
  // The reference tests the branch the wrong way round in rows 5–6: the cos term when
  // |sin| < 0.7, the sin term otherwise.
  const auto& p = parameters_;
  const double t1 = q[6], t2 = q[7];
  out(4, 6) = p.lengths[0] * (usesXBranch(t1) ? std::sin(t1) : std::cos(t1)) * qp[6];
  out(5, 7) = p.lengths[3] * (usesXBranch(t2) ? std::sin(t2) : std::cos(t2)) * qp[7];
}

void FiveBar::forces(ConstVectorRef, ConstVectorRef, double, VectorRef Q) const {
  const auto& p = parameters_;
  const auto& m = p.masses;
  Q.setZero();
  Q[1] = 0.5 * p.gravity * (m[0] + m[1]);
  Q[3] = 0.5 * p.gravity * (m[1] + m[2]);
  Q[5] = 0.5 * p.gravity * (m[2] + m[3]);
  Q[6] = p.constantTorque[0];
  Q[7] = p.constantTorque[1];
}

void FiveBar::forceJacobians(ConstVectorRef, ConstVectorRef, double, MatrixRef K,
                             MatrixRef C) const {
  K.setZero();
  C.setZero();
}

double FiveBar::potentialEnergy(ConstVectorRef q) const {
  const auto& p = parameters_;
  const auto& m = p.masses;
  return -0.5 * p.gravity *
         (m[0] * (q[1] + p.fixedA.y()) + m[1] * (q[1] + q[3]) + m[2] * (q[3] + q[5]) +
          m[3] * (q[5] + p.fixedB.y()));
}

std::vector<PlanarBody> FiveBar::planarBodies() const {
  const PlanarPoint a{true, -1, -1, parameters_.fixedA};
  const PlanarPoint b{true, -1, -1, parameters_.fixedB};
  const PlanarPoint p1{false, 0, 1, Eigen::Vector2d::Zero()};
  const PlanarPoint p2{false, 2, 3, Eigen::Vector2d::Zero()};
  const PlanarPoint p3{false, 4, 5, Eigen::Vector2d::Zero()};
  return {{"crank1", a, p1, 6},
          {"coupler1", p1, p2, -1},
          {"coupler2", p2, p3, -1},
          {"crank2", p3, b, 7}};
}

std::unique_ptr<Model> FiveBar::withErrors(const ModelErrors& errors) const {
  using Kind = ModelErrors::Kind;
  for (const Kind kind : {Kind::dampingRemoved, Kind::dampingAdded})
    if (errors.has(kind))
      throw InputError("model 'fivebar' has no damping, so the model error '" +
                       ModelErrors::name(kind) + "' cannot be applied to it");
  FiveBarParameters p = parameters_;
  const double s = errors.scale;
  if (errors.has(Kind::gravity)) p.gravity += 1.0 * s;
  if (errors.has(Kind::initialPosition)) p.initialAngles.array() += s * std::numbers::pi / 16.0;
  if (errors.has(Kind::initialVelocity)) p.initialAngularVelocities.array() += 10.0 * s;
  if (errors.has(Kind::barLength)) p.lengths[0] *= (100.0 + s) / 100.0;
  if (errors.has(Kind::mass)) p.masses[0] *= (100.0 + 10.0 * s) / 100.0;
  if (errors.has(Kind::constantTorque)) p.constantTorque.setZero();
  return std::make_unique<FiveBar>(p);
}

}  // namespace mbobs::models

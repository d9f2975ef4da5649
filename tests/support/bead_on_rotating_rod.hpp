#pragma once
// Driving (rheonomic) constraints Φ(q) = b(t) for tests: a bead sliding without friction on a rod
// that is driven to rotate at a constant rate ω in a horizontal plane. With s the distance along
// the rod, s̈ = ω² s, so from rest on the rod s(t) = s₀ cosh(ω t).
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "mbobs/model.hpp"

namespace mbobs_test {

// q = [x, y, θ, s]: bead position, rod angle (driven: θ = ω t), distance along the rod (DOF).
class BeadOnRotatingRod final : public mbobs::Model {
public:
  BeadOnRotatingRod(double omega, double s0) : omega_(omega), s0_(s0) { setDependentIndices(); }
  double omega() const { return omega_; }
  double initialDistance() const { return s0_; }
  /// The analytic motion from rest on the rod at s₀: s(t) = s₀ cosh(ω t) (m).
  double distance(double t) const { return s0_ * std::cosh(omega_ * t); }
  std::string name() const override { return "bead-on-rotating-rod"; }
  int coordinateCount() const override { return 4; }
  int constraintCount() const override { return 3; }
  const std::vector<int>& independentIndices() const override { return independent_; }
  std::vector<std::string> coordinateNames() const override { return {"x", "y", "theta", "s"}; }
  Eigen::VectorXd initialPositionGuess() const override {
    Eigen::VectorXd q(4);
    q << s0_, 0.0, 0.0, s0_;
    return q;
  }
  Eigen::VectorXd initialIndependentVelocity() const override { return Eigen::VectorXd::Zero(1); }
  void massMatrix(mbobs::ConstVectorRef, mbobs::MatrixRef M) const override {
    M.setZero();
    M(0, 0) = M(1, 1) = mass_;
  }
  void constraints(mbobs::ConstVectorRef q, mbobs::VectorRef phi) const override {
    phi[0] = q[0] - q[3] * std::cos(q[2]);
    phi[1] = q[1] - q[3] * std::sin(q[2]);
    phi[2] = q[2];
  }
  void constraintJacobian(mbobs::ConstVectorRef q, mbobs::MatrixRef J) const override {
    J.setZero();
    J(0, 0) = 1.0;
    J(0, 2) = q[3] * std::sin(q[2]);
    J(0, 3) = -std::cos(q[2]);
    J(1, 1) = 1.0;
    J(1, 2) = -q[3] * std::cos(q[2]);
    J(1, 3) = -std::sin(q[2]);
    J(2, 2) = 1.0;
  }
  void constraintJacobianDot(mbobs::ConstVectorRef q, mbobs::ConstVectorRef v,
                             mbobs::MatrixRef out) const override {
    const double c = std::cos(q[2]), s = std::sin(q[2]);
    out.setZero();
    out(0, 2) = v[3] * s + q[3] * c * v[2];
    out(0, 3) = s * v[2];
    out(1, 2) = -v[3] * c + q[3] * s * v[2];
    out(1, 3) = -c * v[2];
  }
  void constraintJacobianDotTimesVelocity(mbobs::ConstVectorRef q, mbobs::ConstVectorRef qp,
                                          mbobs::VectorRef out) const override {
    Eigen::Matrix<double, 3, 4> d;
    constraintJacobianDot(q, qp, d);
    out = d * qp;
  }
  void velocityTermJacobian(mbobs::ConstVectorRef q, mbobs::ConstVectorRef qp,
                            mbobs::MatrixRef out) const override {
    const double c = std::cos(q[2]), s = std::sin(q[2]), w = qp[2], sd = qp[3];
    out.setZero();
    // rows of Φ̇q q̇: [2 ṡ θ̇ sinθ + s θ̇² cosθ, −2 ṡ θ̇ cosθ + s θ̇² sinθ, 0]
    out(0, 2) = 2 * sd * w * c - q[3] * w * w * s;
    out(0, 3) = w * w * c;
    out(1, 2) = 2 * sd * w * s + q[3] * w * w * c;
    out(1, 3) = w * w * s;
  }
  bool hasDrivingConstraints() const override { return true; }
  void drivingTerms(double t, mbobs::VectorRef b, mbobs::VectorRef bDot,
                    mbobs::VectorRef bDdot) const override {
    b.setZero();
    bDot.setZero();
    bDdot.setZero();
    b[2] = omega_ * t;
    bDot[2] = omega_;
  }
  void forces(mbobs::ConstVectorRef, mbobs::ConstVectorRef, double, mbobs::VectorRef Q) const override {
    Q.setZero();
  }
  void forceJacobians(mbobs::ConstVectorRef, mbobs::ConstVectorRef, double, mbobs::MatrixRef K,
                      mbobs::MatrixRef C) const override {
    K.setZero();
    C.setZero();
  }
  double potentialEnergy(mbobs::ConstVectorRef) const override { return 0.0; }
  nlohmann::json parameters() const override { return {{"omega_rad_s", omega_}}; }
  std::unique_ptr<mbobs::Model> withErrors(const mbobs::ModelErrors&) const override {
    return std::make_unique<BeadOnRotatingRod>(omega_, s0_);
  }

private:
  double omega_, s0_, mass_ = 2.0;
  std::vector<int> independent_{3};
};

}  // namespace mbobs_test

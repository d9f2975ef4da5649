#pragma once
/// The kinematic state of a multibody model in its dependent (natural) coordinates.
#include <Eigen/Core>

namespace mbobs {

/// q (n), its first and second time derivatives, and the time t (s). Units follow the
/// coordinates: metres for point coordinates, radians for angles.
struct State {
  Eigen::VectorXd q;
  Eigen::VectorXd qp;
  Eigen::VectorXd qpp;
  double t = 0.0;

  State() = default;
  explicit State(Eigen::Index n) : q(Eigen::VectorXd::Zero(n)), qp(Eigen::VectorXd::Zero(n)),
                                   qpp(Eigen::VectorXd::Zero(n)) {}
};

}  // namespace mbobs

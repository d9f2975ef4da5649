#include "full_jacobian_transition.hpp"

namespace mbobs::filters {

void addFullJacobianTerms(Eigen::MatrixXd& F, const Eigen::MatrixXd& Az, const Eigen::MatrixXd& Azp, double dt) {
  const Eigen::Index f = Az.rows();
  F.block(0, 0, f, f) += (0.5 * dt * dt) * Az;
  F.block(0, f, f, f) += (0.5 * dt * dt) * Azp;
  F.block(f, 0, f, f) += dt * Az;
  F.block(f, f, f, f) += dt * Azp;
}

}  // namespace mbobs::filters

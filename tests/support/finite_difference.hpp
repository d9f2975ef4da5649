#pragma once
// Central finite differences for the Jacobian tests.
#include <functional>

#include <Eigen/Dense>

namespace mbobs_test {

/// Jacobian of the vector function g at x by central differences of step h along each
/// coordinate: column k is (g(x + h e_k) - g(x - h e_k)) / 2h; rows = size of g, columns = size of x.
inline Eigen::MatrixXd jacobianFD(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& g,
                                  const Eigen::VectorXd& x, double h = 1e-6) {
  const Eigen::VectorXd g0 = g(x);
  Eigen::MatrixXd J(g0.size(), x.size());
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    Eigen::VectorXd plus = x, minus = x;
    plus[k] += h;
    minus[k] -= h;
    J.col(k) = (g(plus) - g(minus)) / (2.0 * h);
  }
  return J;
}

}  // namespace mbobs_test

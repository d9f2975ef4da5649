#include "sigma_point_set.hpp"

#include <cmath>

namespace mbobs::filters {

UnscentedWeights unscentedWeights(int dimension, double alpha, double beta, double kappa) {
  const double L = static_cast<double>(dimension);
  const double c = alpha * alpha * (L + kappa);  // L + λ, without the cancellation of λ + L
  UnscentedWeights w;
  w.lambda = c - L;
  w.gamma = std::sqrt(c);
  w.mean0 = w.lambda / c;
  w.covariance0 = w.mean0 + (1.0 - alpha * alpha + beta);
  w.others = 1.0 / (2.0 * c);
  return w;
}

SymmetricSigmaPoints::SymmetricSigmaPoints(int dimension, double alpha, double beta, double kappa)
    : weights_(unscentedWeights(dimension, alpha, beta, kappa)) {
  const int points = 2 * dimension + 1;
  meanWeights_ = Eigen::VectorXd::Constant(points, weights_.others);
  covarianceWeights_ = meanWeights_;
  meanWeights_[0] = weights_.mean0;
  covarianceWeights_[0] = weights_.covariance0;
}

void SymmetricSigmaPoints::draw(const Eigen::VectorXd& x, const Eigen::MatrixXd& S, Eigen::MatrixXd& sigma) const {
  sigma.col(0) = x;
  for (Eigen::Index i = 0; i < S.cols(); ++i) {
    sigma.col(2 * i + 1) = x + weights_.gamma * S.col(i);
    sigma.col(2 * i + 2) = x - weights_.gamma * S.col(i);
  }
}

SphericalSimplexSigmaPoints::SphericalSimplexSigmaPoints(int dimension, double alpha, double beta,
                                                         double centralWeight) {
  const int L = dimension;
  const double W = (1.0 - centralWeight) / (L + 1);
  unit_ = Eigen::MatrixXd::Zero(L, L + 2);
  unit_(0, 1) = -1.0 / std::sqrt(2.0 * W);
  unit_(0, 2) = 1.0 / std::sqrt(2.0 * W);
  for (int j = 2; j <= L; ++j) {
    const double scale = 1.0 / std::sqrt(j * (j + 1.0) * W);
    for (int i = 1; i <= j; ++i) unit_(j - 1, i) = -scale;
    unit_(j - 1, j + 1) = j * scale;
  }
  scaled_ = alpha * unit_;
  const double a2 = alpha * alpha;
  meanWeights_ = Eigen::VectorXd::Constant(L + 2, W / a2);
  meanWeights_[0] = centralWeight / a2 + (1.0 - 1.0 / a2);
  covarianceWeights_ = meanWeights_;
  covarianceWeights_[0] = meanWeights_[0] + (1.0 - a2 + beta);
}

void SphericalSimplexSigmaPoints::draw(const Eigen::VectorXd& x, const Eigen::MatrixXd& S,
                                       Eigen::MatrixXd& sigma) const {
  sigma.noalias() = S.triangularView<Eigen::Lower>() * scaled_;
  sigma.colwise() += x;
}

}  // namespace mbobs::filters

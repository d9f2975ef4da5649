#pragma once
/// Where a sigma-point filter places its points about N(x, P) and how it weighs them: the
/// strategy that tells the unscented filters apart (SigmaPointFilter does the rest).
///
/// count() points; column 0 of a draw is the mean x itself, so that weighted means can be taken
/// as X₀ + Σ_{j≥1} w_m (X_j − X₀) (SigmaPointFilter). Weights: Σ w_m = 1; the covariance
/// weights reproduce P: Σ w_c (X_j − x)(X_j − x)ᵀ = P for every set below.
#include <memory>

#include <Eigen/Core>

namespace mbobs::filters {

/// Scaled unscented transform constants for dimension L (as mbeEstimatorUKF): with
/// c = α²(L + κ) = L + λ, λ = c − L, γ = √c, w_m0 = λ/c, w_c0 = w_m0 + 1 − α² + β, w_i = 1/(2c)
/// for the other 2L points.
struct UnscentedWeights {
  double lambda = 0.0;
  double gamma = 0.0;
  double mean0 = 0.0;
  double covariance0 = 0.0;
  double others = 0.0;
};
UnscentedWeights unscentedWeights(int dimension, double alpha, double beta, double kappa);

class SigmaPointSet {
public:
  virtual ~SigmaPointSet() = default;
  Eigen::Index count() const { return meanWeights_.size(); }
  const Eigen::VectorXd& meanWeights() const { return meanWeights_; }
  const Eigen::VectorXd& covarianceWeights() const { return covarianceWeights_; }
  /// sigma (L × count(), sized by the caller) = the points about x (L) for P = S Sᵀ, S (L×L)
  /// lower triangular. Allocates nothing.
  virtual void draw(const Eigen::VectorXd& x, const Eigen::MatrixXd& S, Eigen::MatrixXd& sigma) const = 0;

protected:
  Eigen::VectorXd meanWeights_, covarianceWeights_;
};

/// The symmetric set of the scaled unscented transform (mbeEstimatorUKF): 2L + 1 points,
/// X₂ᵢ₋₁ = x + γ S(:, i), X₂ᵢ = x − γ S(:, i), weights of unscentedWeights().
class SymmetricSigmaPoints final : public SigmaPointSet {
public:
  SymmetricSigmaPoints(int dimension, double alpha, double beta, double kappa);
  const UnscentedWeights& weights() const { return weights_; }
  void draw(const Eigen::VectorXd& x, const Eigen::MatrixXd& S, Eigen::MatrixXd& sigma) const override;

private:
  UnscentedWeights weights_;
};

/// The spherical simplex set (Julier, "The spherical simplex unscented transformation", Proc.
/// American Control Conference 2003), scaled (Julier, "The scaled unscented transformation",
/// ACC 2002): L + 2 points. With 0 ≤ W₀ < 1 and W = (1 − W₀)/(L + 1), the unit points χ_i
/// (zero mean, identity covariance under the weights) are built dimension by dimension:
///   χ⁰ = 0, χ¹ = −1/√(2W), χ² = 1/√(2W) in one dimension; for j = 2..L the previous points get a
///   j-th entry 0 (i = 0), −1/√(j(j+1)W) (i = 1..j), and the new point is (0, …, 0, j/√(j(j+1)W)).
/// Scaled by α: X_i = x + α S χ_i, w_m0 = W₀/α² + 1 − 1/α², w_mi = W/α², w_c0 = w_m0 + 1 − α² + β,
/// w_ci = w_mi. Every point but the central one lies at the same distance α√(L/((L+1)W)) in
/// the whitened space.
class SphericalSimplexSigmaPoints final : public SigmaPointSet {
public:
  SphericalSimplexSigmaPoints(int dimension, double alpha, double beta, double centralWeight);
  /// The unit points χ (L × (L + 2)), before the scaling by α.
  const Eigen::MatrixXd& unitPoints() const { return unit_; }
  void draw(const Eigen::VectorXd& x, const Eigen::MatrixXd& S, Eigen::MatrixXd& sigma) const override;

private:
  Eigen::MatrixXd unit_, scaled_;  // χ and α χ
};

}  // namespace mbobs::filters

#pragma once
// Evaluation of a model's Φq, Φ̇q(q, v), M, K and C on fixed sparsity patterns, for the sparse
// path. A model with hasSparseStructure() fills the values itself; for any other model the
// dense methods are evaluated into workspaces held here and the pattern entries picked, so
// neither allocates per call. Also the sparse products the formulations need.
#include <vector>

#include <Eigen/Core>

#include "mbobs/model.hpp"

namespace mbobs::detail {

class SparseEvaluation {
public:
  explicit SparseEvaluation(const Model& model);

  const SparsityPattern& jacobianPattern() const { return jacobian_; }
  const SparsityPattern& massPattern() const { return mass_; }
  const SparsityPattern& forcePattern() const { return force_; }

  void jacobian(ConstVectorRef q, VectorRef values);
  void jacobianDot(ConstVectorRef q, ConstVectorRef v, VectorRef values);
  void massMatrix(ConstVectorRef q, VectorRef values);
  /// K and C on forcePattern(), with `symmetrize` their SYMMETRIC PARTS ½(K + Kᵀ), ½(C + Cᵀ):
  /// the sparse ALI3-P's Cholesky tangent reads one triangle, and its mass-orthogonal
  /// projections must use the same W as the tangent (a quasi-Newton iteration for a model with
  /// unsymmetric K, C); its LU tangent takes them as they are.
  void forceJacobians(ConstVectorRef q, ConstVectorRef qp, double t, VectorRef k, VectorRef c, bool symmetrize = true);

private:
  const Model& model_;
  bool native_;
  SparsityPattern jacobian_, mass_, force_;
  std::vector<int> forceTranspose_;  ///< entry of (c, r) for entry (r, c) of force_
  Eigen::MatrixXd denseMN_, denseNN_, denseNN2_;
};

/// y += scale·A x for A (pattern, values).
inline void multiplyAdd(const SparsityPattern& p, const Eigen::VectorXd& values, ConstVectorRef x,
                        double scale, VectorRef y) {
  for (std::size_t k = 0; k < p.size(); ++k)
    y[p.row[k]] += scale * values[static_cast<Eigen::Index>(k)] * x[p.col[k]];
}

/// y += scale·Aᵀ x.
inline void multiplyTransposeAdd(const SparsityPattern& p, const Eigen::VectorXd& values,
                                 ConstVectorRef x, double scale, VectorRef y) {
  for (std::size_t k = 0; k < p.size(); ++k)
    y[p.col[k]] += scale * values[static_cast<Eigen::Index>(k)] * x[p.row[k]];
}

}  // namespace mbobs::detail

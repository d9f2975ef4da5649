#include "sparse_evaluation.hpp"

#include <algorithm>
#include <string>
#include <vector>

namespace mbobs::detail {

namespace {
void pick(const SparsityPattern& pattern, const Eigen::MatrixXd& dense, VectorRef values) {
  for (std::size_t k = 0; k < pattern.size(); ++k)
    values[static_cast<Eigen::Index>(k)] = dense(pattern.row[k], pattern.col[k]);
}

void check(const SparsityPattern& p, int rows, int cols, const Model& model, const char* what) {
  if (p.rows != rows || p.cols != cols || p.row.size() != p.col.size())
    throw InputError("model '" + model.name() + "': the sparsity pattern of " + what +
                     " does not match the model's size");
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p.row[k] < 0 || p.row[k] >= rows || p.col[k] < 0 || p.col[k] >= cols)
      throw InputError("model '" + model.name() + "': the sparsity pattern of " + what +
                       " has an entry outside the matrix");
  // One value per entry: an entry listed twice would have its value split or counted twice by
  // the evaluations that read a dense matrix on the pattern.
  std::vector<long long> keys(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) keys[k] = static_cast<long long>(p.col[k]) * rows + p.row[k];
  std::sort(keys.begin(), keys.end());
  const auto repeated = std::adjacent_find(keys.begin(), keys.end());
  if (repeated != keys.end())
    throw InputError("model '" + model.name() + "': the sparsity pattern of " + what + " has entry (" +
                     std::to_string(*repeated % rows) + ", " + std::to_string(*repeated / rows) +
                     ") twice: expected each entry once");
}
}  // namespace

SparseEvaluation::SparseEvaluation(const Model& model)
    : model_(model),
      native_(model.hasSparseStructure()),
      jacobian_(model.constraintJacobianPattern()),
      mass_(model.massMatrixPattern()),
      force_(model.forceJacobianPattern()) {
  const int n = model.coordinateCount();
  const int m = model.constraintCount();
  check(jacobian_, m, n, model, "the constraint Jacobian");
  check(mass_, n, n, model, "the mass matrix");
  check(force_, n, n, model, "the force Jacobians");
  // The entry of (c, r) for each entry (r, c), for the symmetric parts.
  std::vector<int> slot(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), -1);
  for (std::size_t k = 0; k < force_.size(); ++k)
    slot[static_cast<std::size_t>(force_.row[k]) * static_cast<std::size_t>(n) + static_cast<std::size_t>(force_.col[k])] =
        static_cast<int>(k);
  forceTranspose_.resize(force_.size());
  for (std::size_t k = 0; k < force_.size(); ++k) {
    const int t = slot[static_cast<std::size_t>(force_.col[k]) * static_cast<std::size_t>(n) +
                       static_cast<std::size_t>(force_.row[k])];
    if (t < 0)
      throw InputError("model '" + model.name() + "': the sparsity pattern of the force Jacobians has entry (" +
                       std::to_string(force_.row[k]) + ", " + std::to_string(force_.col[k]) +
                       ") but not its transpose: expected both triangles");
    forceTranspose_[k] = t;
  }
  if (!native_) {
    denseMN_.resize(m, n);
    denseNN_.resize(n, n);
    denseNN2_.resize(n, n);
  }
}

void SparseEvaluation::jacobian(ConstVectorRef q, VectorRef values) {
  if (native_) return model_.constraintJacobianValues(q, values);
  model_.constraintJacobian(q, denseMN_);
  pick(jacobian_, denseMN_, values);
}

void SparseEvaluation::jacobianDot(ConstVectorRef q, ConstVectorRef v, VectorRef values) {
  if (native_) return model_.constraintJacobianDotValues(q, v, values);
  model_.constraintJacobianDot(q, v, denseMN_);
  pick(jacobian_, denseMN_, values);
}

void SparseEvaluation::massMatrix(ConstVectorRef q, VectorRef values) {
  if (native_) return model_.massMatrixValues(q, values);
  model_.massMatrix(q, denseNN_);
  pick(mass_, denseNN_, values);
}

void SparseEvaluation::forceJacobians(ConstVectorRef q, ConstVectorRef qp, double t, VectorRef k,
                                      VectorRef c, bool symmetrize) {
  if (native_) {
    model_.forceJacobianValues(q, qp, t, k, c);
  } else {
    model_.forceJacobians(q, qp, t, denseNN_, denseNN2_);
    pick(force_, denseNN_, k);
    pick(force_, denseNN2_, c);
  }
  if (!symmetrize) return;
  // Symmetric parts: each pair (r, c), (c, r) gets its mean (a no-op on symmetric K and C).
  for (std::size_t e = 0; e < forceTranspose_.size(); ++e) {
    const auto t2 = static_cast<Eigen::Index>(forceTranspose_[e]);
    const auto e2 = static_cast<Eigen::Index>(e);
    if (t2 <= e2) continue;
    const double kMean = 0.5 * (k[e2] + k[t2]), cMean = 0.5 * (c[e2] + c[t2]);
    k[e2] = k[t2] = kMean;
    c[e2] = c[t2] = cMean;
  }
}

}  // namespace mbobs::detail

#include "small_cholesky.hpp"

#include <Eigen/Cholesky>

namespace mbobs::filters {
namespace {

// x ← L⁻ᵀ L⁻¹ x for one column x of `n` entries at `x`.
void plainSolve(const Eigen::Ref<const Eigen::MatrixXd>& L, double* x) {
  const Eigen::Index n = L.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    double value = x[i];
    for (Eigen::Index k = 0; k < i; ++k) value -= L(i, k) * x[k];
    x[i] = value / L(i, i);
  }
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    double value = x[i];
    for (Eigen::Index k = i + 1; k < n; ++k) value -= L(k, i) * x[k];
    x[i] = value / L(i, i);
  }
}

}  // namespace

bool blockedCholeskyInPlace(Eigen::Ref<Eigen::MatrixXd> S) {
  // LLT's pivot test (x ≤ 0) lets a NaN through: the lower triangle is tested first.
  for (Eigen::Index j = 0; j < S.cols(); ++j)
    if (!S.col(j).tail(S.rows() - j).allFinite()) return false;
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(S);
  return llt.info() == Eigen::Success;
}

bool choleskyInPlace(Eigen::Ref<Eigen::MatrixXd> S) {
  if (S.rows() <= kPlainCholeskyRows) return choleskyAccepts<0>(S.data(), S.data(), S.rows(), S.outerStride());
  return blockedCholeskyInPlace(S);
}

void choleskySolveInPlace(const Eigen::Ref<const Eigen::MatrixXd>& factor, Eigen::Ref<Eigen::MatrixXd> B) {
  if (factor.rows() <= kPlainCholeskyRows) {
    for (Eigen::Index c = 0; c < B.cols(); ++c) plainSolve(factor, B.col(c).data());
    return;
  }
  const auto L = factor.triangularView<Eigen::Lower>();
  L.solveInPlace(B);
  L.transpose().solveInPlace(B);
}

}  // namespace mbobs::filters

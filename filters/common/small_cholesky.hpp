#pragma once
/// Cholesky factorization S = L Lᵀ in place and solves with it, for the small innovation and
/// constraint covariances of the filters (2 to 40 rows): plain loops up to kPlainCholeskyRows,
/// where Eigen's blocked LLT kernels cost more in dispatch than in arithmetic (SCKF's and
/// DIEKFpm's constraint iterations, docs/performance.md), Eigen's LLT above.
#include <cmath>
#include <limits>

#include <Eigen/Core>

namespace mbobs::filters {

constexpr Eigen::Index kPlainCholeskyRows = 48;

/// Unblocked Cholesky, column by column, of the lower triangle of the n × n column-major a
/// (column stride `stride` ≥ n) into l (same layout; l may be a). N > 0 fixes n = stride = N at
/// compile time (the loops unroll), N = 0 reads them at run time. False if a pivot is not
/// positive and finite; a NaN or Inf anywhere in the triangle reaches a later pivot.
template <int N>
bool choleskyAccepts(const double* a, double* l, Eigen::Index runtimeSize, Eigen::Index runtimeStride) {
  const Eigen::Index n = N > 0 ? N : runtimeSize;
  const Eigen::Index ld = N > 0 ? N : runtimeStride;
  for (Eigen::Index j = 0; j < n; ++j) {
    double pivot = a[j * ld + j];
    for (Eigen::Index k = 0; k < j; ++k) pivot -= l[k * ld + j] * l[k * ld + j];
    if (!(pivot > 0.0 && pivot < std::numeric_limits<double>::infinity())) return false;
    const double diagonal = std::sqrt(pivot);
    l[j * ld + j] = diagonal;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double value = a[j * ld + i];
      for (Eigen::Index k = 0; k < j; ++k) value -= l[k * ld + i] * l[k * ld + j];
      l[j * ld + i] = value / diagonal;
    }
  }
  return true;
}

/// Eigen's blocked LLT of the lower triangle of the square S, in place, refusing a NaN or Inf
/// there (LLT's own pivot test lets a NaN through): choleskyInPlace's path above
/// kPlainCholeskyRows.
bool blockedCholeskyInPlace(Eigen::Ref<Eigen::MatrixXd> S);

/// Overwrites the lower triangle of the square S with L (the strict upper triangle is left as
/// it was). Returns false, with S partly overwritten, if S is not positive definite or a pivot
/// is not finite (a NaN or Inf anywhere in the lower triangle reaches a pivot).
bool choleskyInPlace(Eigen::Ref<Eigen::MatrixXd> S);

/// B ← (L Lᵀ)⁻¹ B, with L the lower triangle that choleskyInPlace left in `factor` (n × n;
/// B: n × any number of columns, a vector among them).
void choleskySolveInPlace(const Eigen::Ref<const Eigen::MatrixXd>& factor, Eigen::Ref<Eigen::MatrixXd> B);

}  // namespace mbobs::filters

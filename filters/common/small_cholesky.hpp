#pragma once
/// Cholesky factorization S = L Lᵀ in place and solves with it, for the small innovation and
/// constraint covariances of the filters (2 to 40 rows): plain loops up to kPlainCholeskyRows,
/// where Eigen's blocked LLT kernels cost more in dispatch than in arithmetic (SCKF's and
/// DIEKFpm's constraint iterations, docs/performance.md), Eigen's LLT above.
#include <Eigen/Core>

namespace mbobs::filters {

constexpr Eigen::Index kPlainCholeskyRows = 48;

/// Overwrites the lower triangle of the square S with L (the strict upper triangle is left as
/// it was). Returns false, with S partly overwritten, if S is not positive definite or a pivot
/// is not finite (a NaN or Inf anywhere in the lower triangle reaches a pivot).
bool choleskyInPlace(Eigen::Ref<Eigen::MatrixXd> S);

/// B ← (L Lᵀ)⁻¹ B, with L the lower triangle that choleskyInPlace left in `factor` (n × n;
/// B: n × any number of columns, a vector among them).
void choleskySolveInPlace(const Eigen::Ref<const Eigen::MatrixXd>& factor, Eigen::Ref<Eigen::MatrixXd> B);

}  // namespace mbobs::filters

#pragma once
/// LU with partial pivoting, P A = L U, of a dense n×n matrix: the factorization behind the
/// dense path (ALI3-P's tangent matrix, the kinematics' Φd, the reduced systems of the
/// derivatives). Storage is sized once at construction; factorize and the solves allocate
/// nothing.
///
/// Why not Eigen's PartialPivLU alone: at the sizes of the linkages (n ≈ 4–10) its dynamic-size
/// kernels spend most of their time dispatching (one 5×5 factorization with its pivot check
/// 1,995 instructions, one solve 669, against 571 and 212 here; callgrind), several times
/// the arithmetic. Up to kSmallSize this class runs the plain right-looking algorithm on
/// contiguous columns (the same pivots: the first entry of largest magnitude in the column);
/// above it, where blocking pays, it delegates to Eigen.
#include <vector>

#include <Eigen/LU>

#include "mbobs/model.hpp"

namespace mbobs::detail {

class LuFactorization {
public:
  /// Sizes from which Eigen's blocked algorithm is used (Eigen itself runs unblocked up to 16).
  static constexpr int kSmallSize = 16;

  explicit LuFactorization(int n);
  int size() const { return n_; }

  /// Factorizes A (n×n). Returns false, leaving the factorization unusable, if A is not finite
  /// or singular to `relativePivotTolerance`: the smallest |U_kk| is not above
  /// relativePivotTolerance times the largest.
  bool factorize(ConstMatrixRef A, double relativePivotTolerance);
  /// As factorize(A) with A = the given columns of `source` (rows × `leadingDimension`
  /// column-major storage with n rows), copied straight into the factorization.
  bool factorizeColumns(const double* source, Eigen::Index leadingDimension, const std::vector<int>& columns,
                        double relativePivotTolerance);
  /// x = A⁻¹ b (x may be b).
  void solve(ConstVectorRef b, VectorRef x) const;
  /// B ← A⁻¹ B for `count` columns of n entries, `leadingDimension` apart.
  void solveColumnsInPlace(double* B, Eigen::Index leadingDimension, Eigen::Index count) const;
  /// x ← A⁻ᵀ x.
  void solveTransposedInPlace(VectorRef x) const;

private:
  /// Small n: factorizes lu_, which holds A (finite), in place.
  bool factorizeCopy(double relativePivotTolerance);
  int n_;
  Eigen::MatrixXd lu_;             // small n: L (unit, below the diagonal) and U
  std::vector<int> interchange_;   // small n: row k was swapped with row interchange_[k] ≥ k
  Eigen::PartialPivLU<Eigen::MatrixXd> large_;  // n > kSmallSize
  Eigen::MatrixXd gathered_;                     // n > kSmallSize: factorizeColumns' input
};

}  // namespace mbobs::detail

#pragma once
/// Least-squares solves with a rows×cols matrix A of full column rank (rows ≥ cols): the
/// dependent block Φd of a model with redundant constraints, m rows for n − f dependent
/// coordinates. Householder QR with column pivoting, A P = Q R, reveals the column rank (a
/// rank below cols is a singular configuration, as a zero pivot is for the square LU). For b
/// in A's range (the velocity and acceleration problems of consistent constraints) solve()
/// is exact; off it (a Newton step of the position problem off the manifold) it is the
/// Gauss–Newton step. Storage is sized once at construction: factorize and the solves
/// allocate nothing.
#include <vector>

#include <Eigen/QR>

#include "mbobs/model.hpp"

namespace mbobs::detail {

class LeastSquaresFactorization {
public:
  LeastSquaresFactorization(Eigen::Index rows, Eigen::Index cols);
  Eigen::Index rows() const { return matrix_.rows(); }
  Eigen::Index cols() const { return matrix_.cols(); }

  /// Factorizes A = the given columns of `source` (rows × `leadingDimension` column-major
  /// storage). Returns false, leaving the factorization unusable, if A is not finite or its
  /// column rank is below cols at relativeTolerance (a pivot |R_kk| not above relativeTolerance
  /// times the largest).
  bool factorizeColumns(const double* source, Eigen::Index leadingDimension, const std::vector<int>& columns,
                        double relativeTolerance);
  /// x (cols) = argmin ‖A x − b‖₂ for b (rows); x may overlap b (b is read first).
  void solve(const double* b, double* x);
  /// The minimum-norm y (rows) with Aᵀ y = w (cols); y may overlap w.
  void solveTransposed(const double* w, double* y);

private:
  Eigen::MatrixXd matrix_;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr_;
  Eigen::VectorXd work_;  // rows
};

}  // namespace mbobs::detail

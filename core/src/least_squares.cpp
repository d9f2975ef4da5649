#include "least_squares.hpp"

namespace mbobs::detail {

namespace {
// x ← H_k x with H_k = I − τ v vᵀ, v = [1; the essential part below the diagonal of column k of
// the packed QR]. Plain loops: Eigen's HouseholderSequence allocates a temporary per reflector
// when applied to a vector.
void reflect(const Eigen::MatrixXd& qr, const Eigen::VectorXd& tau, Eigen::Index k, Eigen::VectorXd& x) {
  const Eigen::Index m = qr.rows();
  const double* v = qr.data() + k * m;
  double s = x[k];
  for (Eigen::Index i = k + 1; i < m; ++i) s += v[i] * x[i];
  s *= tau[k];
  x[k] -= s;
  for (Eigen::Index i = k + 1; i < m; ++i) x[i] -= s * v[i];
}
}  // namespace

LeastSquaresFactorization::LeastSquaresFactorization(Eigen::Index rows, Eigen::Index cols)
    : matrix_(rows, cols), qr_(rows, cols), work_(rows) {}

bool LeastSquaresFactorization::factorizeColumns(const double* source, Eigen::Index leadingDimension,
                                                 const std::vector<int>& columns, double relativeTolerance) {
  const Eigen::Index m = matrix_.rows();
  for (std::size_t j = 0; j < columns.size(); ++j) {
    const double* column = source + static_cast<Eigen::Index>(columns[j]) * leadingDimension;
    for (Eigen::Index r = 0; r < m; ++r) matrix_(r, static_cast<Eigen::Index>(j)) = column[r];
  }
  if (!matrix_.allFinite()) return false;
  qr_.setThreshold(relativeTolerance);
  qr_.compute(matrix_);
  return qr_.rank() == matrix_.cols();
}

void LeastSquaresFactorization::solve(const double* b, double* x) {
  const Eigen::Index m = matrix_.rows(), c = matrix_.cols();
  for (Eigen::Index r = 0; r < m; ++r) work_[r] = b[r];
  // Qᵀ b, then R y = (Qᵀ b)(0:c), x = P y.
  for (Eigen::Index k = 0; k < c; ++k) reflect(qr_.matrixQR(), qr_.hCoeffs(), k, work_);  // Q = H_0 ⋯ H_{c−1}
  qr_.matrixQR().topLeftCorner(c, c).triangularView<Eigen::Upper>().solveInPlace(work_.head(c));
  const auto& permutation = qr_.colsPermutation().indices();
  for (Eigen::Index k = 0; k < c; ++k) x[permutation[k]] = work_[k];
}

void LeastSquaresFactorization::solveTransposed(const double* w, double* y) {
  const Eigen::Index m = matrix_.rows(), c = matrix_.cols();
  // Aᵀ = P Rᵀ Qᵀ: u = Qᵀ y solves Rᵀ u(0:c) = Pᵀ w, and u(c:m) = 0 gives the y of least norm
  // (the one in A's range).
  const auto& permutation = qr_.colsPermutation().indices();
  for (Eigen::Index k = 0; k < c; ++k) work_[k] = w[permutation[k]];
  work_.tail(m - c).setZero();
  qr_.matrixQR().topLeftCorner(c, c).triangularView<Eigen::Upper>().transpose().solveInPlace(work_.head(c));
  for (Eigen::Index k = c - 1; k >= 0; --k) reflect(qr_.matrixQR(), qr_.hCoeffs(), k, work_);
  for (Eigen::Index r = 0; r < m; ++r) y[r] = work_[r];
}

}  // namespace mbobs::detail

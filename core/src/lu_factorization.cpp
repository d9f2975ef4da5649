#include "lu_factorization.hpp"

#include <cmath>
#include <utility>

namespace mbobs::detail {

namespace {
// The kernels, on column-major storage with leading dimension n. Instantiated for each small n
// (N > 0: the loops have constant trip counts, which the compiler unrolls instead of wrapping
// them in the vector prologues and epilogues that cost more than the arithmetic at n ≈ 5) and
// once for a run-time n (N = 0).
template <int N>
void factorizeKernel(double* a, int* interchange, int runtimeSize, double& smallest, double& largest) {
  const int n = N > 0 ? N : runtimeSize;
#pragma GCC unroll 8
  for (int k = 0; k < n; ++k) {
    double* column = a + k * n;
    int pivotRow = k;
    double pivotMagnitude = std::abs(column[k]);
    for (int i = k + 1; i < n; ++i)
      if (std::abs(column[i]) > pivotMagnitude) {
        pivotMagnitude = std::abs(column[i]);
        pivotRow = i;
      }
    interchange[k] = pivotRow;
    if (pivotRow != k)
      for (int j = 0; j < n; ++j) std::swap(a[j * n + k], a[j * n + pivotRow]);
    if (k == 0 || pivotMagnitude < smallest) smallest = pivotMagnitude;
    if (pivotMagnitude > largest) largest = pivotMagnitude;
    // A zero or NaN pivot: the factorization is refused by the caller.
    if (!(pivotMagnitude > 0.0)) continue;
    const double inverse = 1.0 / column[k];
    double* __restrict multipliers = column;
    for (int i = k + 1; i < n; ++i) multipliers[i] *= inverse;
    for (int j = k + 1; j < n; ++j) {
      double* __restrict target = a + j * n;  // another column than `multipliers`
      const double factor = target[k];
      if (factor == 0.0) continue;
      for (int i = k + 1; i < n; ++i) target[i] -= multipliers[i] * factor;
    }
  }
}

template <int N>
void solveKernel(const double* a, const int* interchange, int runtimeSize, double* v) {
  const int n = N > 0 ? N : runtimeSize;
  for (int k = 0; k < n; ++k) std::swap(v[k], v[interchange[k]]);
#pragma GCC unroll 8
  for (int k = 0; k < n; ++k) {  // L y = P b (unit diagonal)
    const double* column = a + k * n;
    const double value = v[k];
    for (int i = k + 1; i < n; ++i) v[i] -= column[i] * value;
  }
#pragma GCC unroll 8
  for (int k = n - 1; k >= 0; --k) {  // U x = y
    const double* column = a + k * n;
    v[k] /= column[k];
    const double value = v[k];
    for (int i = 0; i < k; ++i) v[i] -= column[i] * value;
  }
}

template <int N>
void solveTransposedKernel(const double* a, const int* interchange, int runtimeSize, double* v) {
  const int n = N > 0 ? N : runtimeSize;
#pragma GCC unroll 8
  for (int k = 0; k < n; ++k) {  // Uᵀ y = w (column k of U is row k of Uᵀ)
    const double* column = a + k * n;
    double sum = v[k];
    for (int i = 0; i < k; ++i) sum -= column[i] * v[i];
    v[k] = sum / column[k];
  }
#pragma GCC unroll 8
  for (int k = n - 1; k >= 0; --k) {  // Lᵀ z = y (unit diagonal)
    const double* column = a + k * n;
    double sum = v[k];
    for (int i = k + 1; i < n; ++i) sum -= column[i] * v[i];
    v[k] = sum;
  }
  for (int k = n - 1; k >= 0; --k) std::swap(v[k], v[interchange[k]]);
}

// Copies the n×n matrix whose column j starts at columnAt(j) into a (column-major) by plain loops
// (Eigen's assignment from a Ref costs more than the 25 entries of a 5×5); false if an entry is not
// finite (0·x is NaN for a NaN or an infinite x, and poisons the sum).
template <typename ColumnAt>
bool copyFinite(int n, ColumnAt columnAt, double* a) {
  double poison = 0.0;
  for (int j = 0; j < n; ++j) {
    const double* column = columnAt(j);
    for (int i = 0; i < n; ++i) {
      a[j * n + i] = column[i];
      poison += 0.0 * column[i];
    }
  }
  return poison == 0.0;
}

// The smallest |U_kk| above the tolerance relative to the largest; NaN fails both comparisons,
// so a NaN pivot is refused too.
inline bool pivotsAccepted(double smallest, double largest, double relativePivotTolerance) {
  return smallest > relativePivotTolerance * largest && std::isfinite(largest);
}

// Calls kernel.template operator()<N>() for the compile-time N equal to n (1 … 8), else <0>.
template <typename Kernel>
void dispatch(int n, Kernel&& kernel) {
  switch (n) {
    case 1: kernel.template operator()<1>(); break;
    case 2: kernel.template operator()<2>(); break;
    case 3: kernel.template operator()<3>(); break;
    case 4: kernel.template operator()<4>(); break;
    case 5: kernel.template operator()<5>(); break;
    case 6: kernel.template operator()<6>(); break;
    case 7: kernel.template operator()<7>(); break;
    case 8: kernel.template operator()<8>(); break;
    default: kernel.template operator()<0>(); break;
  }
}
}  // namespace

LuFactorization::LuFactorization(int n)
    : n_(n), lu_(n <= kSmallSize ? n : 0, n <= kSmallSize ? n : 0),
      interchange_(static_cast<std::size_t>(n <= kSmallSize ? n : 0)), large_(n > kSmallSize ? n : 0),
      gathered_(n > kSmallSize ? n : 0, n > kSmallSize ? n : 0) {}

bool LuFactorization::factorize(ConstMatrixRef A, double relativePivotTolerance) {
  if (n_ == 0) return true;
  if (n_ > kSmallSize) {
    // Eigen's pivot search and min/max do not propagate NaN: test the entries first.
    if (!A.allFinite()) return false;
    large_.compute(A);
    const auto pivots = large_.matrixLU().diagonal().cwiseAbs();
    return pivotsAccepted(pivots.minCoeff(), pivots.maxCoeff(), relativePivotTolerance);
  }
  const double* source = A.data();
  const Eigen::Index stride = A.outerStride();
  return copyFinite(n_, [&](int j) { return source + j * stride; }, lu_.data()) &&
         factorizeCopy(relativePivotTolerance);
}

bool LuFactorization::factorizeCopy(double relativePivotTolerance) {
  double smallest = 0.0, largest = 0.0;
  dispatch(n_, [&]<int N>() { factorizeKernel<N>(lu_.data(), interchange_.data(), n_, smallest, largest); });
  return pivotsAccepted(smallest, largest, relativePivotTolerance);
}

bool LuFactorization::factorizeColumns(const double* source, Eigen::Index leadingDimension,
                                       const std::vector<int>& columns, double relativePivotTolerance) {
  if (n_ > kSmallSize) {
    // Eigen's blocked path wants a matrix: gather into its input (above 16 the copy is small
    // against the factorization).
    for (int j = 0; j < n_; ++j)
      for (int i = 0; i < n_; ++i) gathered_(i, j) = source[columns[static_cast<std::size_t>(j)] * leadingDimension + i];
    return factorize(gathered_, relativePivotTolerance);
  }
  if (n_ == 0) return true;
  const auto columnAt = [&](int j) { return source + columns[static_cast<std::size_t>(j)] * leadingDimension; };
  return copyFinite(n_, columnAt, lu_.data()) && factorizeCopy(relativePivotTolerance);
}

void LuFactorization::solveColumnsInPlace(double* B, Eigen::Index leadingDimension, Eigen::Index count) const {
  if (n_ > kSmallSize) {
    for (Eigen::Index j = 0; j < count; ++j) {
      Eigen::Map<Eigen::VectorXd> column(B + j * leadingDimension, n_);
      column = large_.solve(column);
    }
    return;
  }
  dispatch(n_, [&]<int N>() {
    for (Eigen::Index j = 0; j < count; ++j)
      solveKernel<N>(lu_.data(), interchange_.data(), n_, B + j * leadingDimension);
  });
}

void LuFactorization::solve(ConstVectorRef b, VectorRef x) const {
  if (n_ > kSmallSize) {
    x.noalias() = large_.solve(b);
    return;
  }
  double* v = x.data();
  const double* source = b.data();
  if (v != source)
    for (int i = 0; i < n_; ++i) v[i] = source[i];  // (x = b through Eigen costs more than n copies)
  dispatch(n_, [&]<int N>() { solveKernel<N>(lu_.data(), interchange_.data(), n_, v); });
}

void LuFactorization::solveTransposedInPlace(VectorRef x) const {
  if (n_ > kSmallSize) {
    // P A = L U, so Aᵀ x = w is Uᵀ Lᵀ (P x) = w: two triangular solves in place, then Pᵀ.
    const auto& lu = large_.matrixLU();
    lu.triangularView<Eigen::Upper>().transpose().solveInPlace(x);
    lu.triangularView<Eigen::UnitLower>().transpose().solveInPlace(x);
    x = large_.permutationP().transpose() * x;
    return;
  }
  dispatch(n_, [&]<int N>() { solveTransposedKernel<N>(lu_.data(), interchange_.data(), n_, x.data()); });
}

}  // namespace mbobs::detail

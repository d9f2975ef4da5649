#include "sparse_lu.hpp"

#include <algorithm>
#include <array>
#include <string>

#include <klu.h>

#include "mbobs/error.hpp"

namespace mbobs::detail {

namespace {
// A refactorization is kept while its reciprocal pivot growth (klu_rgrowth: largest entry of
// the scaled matrix over the largest of U, column by column) stays above this, or above half
// of what the full factorization with pivoting of its sequence achieved: pivot growth up to
// 10³ costs at most three digits of the 16 in the kinematic solves.
constexpr double kMinimumGrowth = 1e-3;
}  // namespace

struct SparseLu::Klu {
  struct Cached {
    klu_numeric* numeric = nullptr;
    double rcondAtFactor = 0.0, rgrowthAtFactor = 0.0;
    long lastUse = -1;
    bool provisional = false;  ///< the diagonal sequence of prepareDiagonalPivots(), not yet judged
  };
  klu_common common{};
  klu_symbolic* symbolic = nullptr;
  std::array<Cached, kCachedStructures> cache;
  int current = -1;
  long clock = 0;
};

SparseLu::SparseLu(int n, const std::vector<std::pair<int, int>>& entries) : n_(n), klu_(std::make_unique<Klu>()) {
  if (n <= 0) throw InputError("sparse LU: the matrix size must be positive");
  std::vector<std::pair<int, int>> byColumn;  // (col, row)
  byColumn.reserve(entries.size());
  for (const auto& [r, c] : entries) {
    if (r < 0 || c < 0 || r >= n || c >= n)
      throw InputError("sparse LU: pattern entry (" + std::to_string(r) + ", " + std::to_string(c) +
                       ") outside the matrix");
    byColumn.emplace_back(c, r);
  }
  std::sort(byColumn.begin(), byColumn.end());
  if (std::adjacent_find(byColumn.begin(), byColumn.end()) != byColumn.end())
    throw InputError("sparse LU: the pattern lists an entry twice");
  columnStart_.assign(static_cast<std::size_t>(n) + 1, 0);
  rowIndex_.resize(byColumn.size());
  for (std::size_t k = 0; k < byColumn.size(); ++k) {
    ++columnStart_[static_cast<std::size_t>(byColumn[k].first) + 1];
    rowIndex_[k] = byColumn[k].second;
  }
  for (int c = 0; c < n; ++c) columnStart_[static_cast<std::size_t>(c) + 1] += columnStart_[static_cast<std::size_t>(c)];
  values_.assign(byColumn.size(), 0.0);

  klu_defaults(&klu_->common);
  klu_->common.halt_if_singular = 0;  // report singularity through the status and rcond
  // Measured on the chains (m up to 256): without the block-triangular pre-ordering and the row
  // scaling a refactorization and solve cost about 20 % less; constraint Jacobians of natural
  // coordinates have rows of comparable size (lengths, and 1 in the angle constraints).
  klu_->common.btf = 0;
  klu_->common.scale = -1;  // (−1: no scaling and no input check; the pattern is built here)
  klu_->symbolic = klu_analyze(n, columnStart_.data(), rowIndex_.data(), &klu_->common);
  if (klu_->symbolic == nullptr)
    throw NumericalError("sparse LU (KLU): symbolic analysis failed, status " + std::to_string(klu_->common.status));
}

SparseLu::~SparseLu() {
  for (auto& cached : klu_->cache)
    if (cached.numeric != nullptr) klu_free_numeric(&cached.numeric, &klu_->common);
  klu_free_symbolic(&klu_->symbolic, &klu_->common);
}

int SparseLu::slot(int row, int col) const {
  if (row < 0 || col < 0 || row >= n_ || col >= n_) return -1;
  const auto begin = rowIndex_.begin() + columnStart_[static_cast<std::size_t>(col)];
  const auto end = rowIndex_.begin() + columnStart_[static_cast<std::size_t>(col) + 1];
  const auto found = std::lower_bound(begin, end, row);
  return found != end && *found == row ? static_cast<int>(found - rowIndex_.begin()) : -1;
}

double SparseLu::factorize() {
  auto& k = *klu_;
  ++k.clock;
  // Refactorize with the pivot sequence in use, then with the other kept ones.
  auto tryRefactor = [&](int c) {
    auto& cached = k.cache[static_cast<std::size_t>(c)];
    if (cached.numeric == nullptr) return false;
    const bool ok = klu_refactor(columnStart_.data(), rowIndex_.data(), values_.data(), k.symbolic,
                                 cached.numeric, &k.common) != 0 &&
                    k.common.status == KLU_OK && klu_rcond(k.symbolic, cached.numeric, &k.common) != 0;
    if (!ok || !(k.common.rcond > 1e-14)) return false;
    if (cached.provisional) {
      // The first matrix on the diagonal sequence: kept if its growth is acceptable, and then
      // the reference of the later refactorizations, as a full factorization's would be.
      if (klu_rgrowth(columnStart_.data(), rowIndex_.data(), values_.data(), k.symbolic, cached.numeric,
                      &k.common) == 0 ||
          !(k.common.rgrowth >= kMinimumGrowth))
        return false;
      cached.provisional = false;
      cached.rcondAtFactor = k.common.rcond;
      cached.rgrowthAtFactor = k.common.rgrowth;
    }
    // The pivot ratio is O(n) to get, the pivot growth O(nnz): while the first has not fallen far
    // below its value at this sequence's full factorization the pivots are still those of a
    // pivoted factorization, and the second is only computed otherwise.
    if (!(k.common.rcond >= 0.1 * cached.rcondAtFactor)) {
      if (klu_rgrowth(columnStart_.data(), rowIndex_.data(), values_.data(), k.symbolic, cached.numeric,
                      &k.common) == 0 ||
          !(k.common.rgrowth >= std::min(kMinimumGrowth, 0.5 * cached.rgrowthAtFactor)))
        return false;
    }
    cached.lastUse = k.clock;
    k.current = c;
    ++refactorizations_;
    return true;
  };
  const int previous = k.current;
  if (previous >= 0 && tryRefactor(previous)) return k.common.rcond;
  for (int c = 0; c < kCachedStructures; ++c)
    if (c != previous && tryRefactor(c)) return k.common.rcond;
  // A full factorization with pivoting, into an unused place or the least recently used one.
  int target = 0;
  for (int c = 1; c < kCachedStructures; ++c)
    if (k.cache[static_cast<std::size_t>(c)].lastUse < k.cache[static_cast<std::size_t>(target)].lastUse) target = c;
  auto& cached = k.cache[static_cast<std::size_t>(target)];
  if (cached.numeric != nullptr) klu_free_numeric(&cached.numeric, &k.common);
  k.current = -1;
  cached.numeric = klu_factor(columnStart_.data(), rowIndex_.data(), values_.data(), k.symbolic, &k.common);
  ++fullFactorizations_;
  if (cached.numeric == nullptr || k.common.status != KLU_OK ||
      klu_rcond(k.symbolic, cached.numeric, &k.common) == 0 || !(k.common.rcond > 1e-14)) {
    if (cached.numeric != nullptr) klu_free_numeric(&cached.numeric, &k.common);
    cached.lastUse = -1;
    throw NumericalError("sparse LU (KLU): the matrix is singular (reciprocal pivot ratio " +
                         std::to_string(k.common.rcond) + ")");
  }
  klu_rgrowth(columnStart_.data(), rowIndex_.data(), values_.data(), k.symbolic, cached.numeric, &k.common);
  cached.rgrowthAtFactor = k.common.rgrowth;
  cached.rcondAtFactor = k.common.rcond;
  cached.lastUse = k.clock;
  k.current = target;
  return k.common.rcond;
}

void SparseLu::prepareDiagonalPivots() {
  auto& k = *klu_;
  for (auto& cached : k.cache)
    if (cached.numeric != nullptr) klu_free_numeric(&cached.numeric, &k.common);
  std::fill(values_.begin(), values_.end(), 0.0);
  for (int c = 0; c < n_; ++c) {
    const int at = slot(c, c);
    if (at < 0) throw InputError("sparse LU: prepareDiagonalPivots needs the diagonal in the pattern");
    values_[static_cast<std::size_t>(at)] = 1.0;
  }
  auto& cached = k.cache[0];
  cached.numeric = klu_factor(columnStart_.data(), rowIndex_.data(), values_.data(), k.symbolic, &k.common);
  if (cached.numeric == nullptr || k.common.status != KLU_OK)
    throw NumericalError("sparse LU (KLU): factorization of the identity failed, status " +
                         std::to_string(k.common.status));
  cached.provisional = true;
  cached.lastUse = ++k.clock;
  k.current = -1;  // no matrix of the caller's factorized yet
  std::fill(values_.begin(), values_.end(), 0.0);
}

void SparseLu::solve(double* b) const {
  auto& k = *klu_;
  if (k.current < 0) throw NumericalError("sparse LU: solve before a successful factorization");
  klu_solve(k.symbolic, k.cache[static_cast<std::size_t>(k.current)].numeric, n_, 1, b, &k.common);
}

void SparseLu::solveTransposed(double* b) const {
  auto& k = *klu_;
  if (k.current < 0) throw NumericalError("sparse LU: solve before a successful factorization");
  klu_tsolve(k.symbolic, k.cache[static_cast<std::size_t>(k.current)].numeric, n_, 1, b, &k.common);
}

}  // namespace mbobs::detail

#pragma once
// A square sparse matrix on a fixed pattern, factorized by KLU (SuiteSparse; Davis & Palamadai
// Natarajan, "Algorithm 907: KLU, a direct sparse solver for circuit simulation problems", ACM
// TOMS 37(3), 2010): BTF + AMD ordering once, then numeric refactorizations that keep the pivot
// sequence and allocate nothing. The kinematics use it for the dependent block Φd of the
// constraint Jacobian on the sparse path.
//
// A pivot sequence stays usable while the pivots it picks stay large against the other entries
// of their columns. Switching constraints (the crank-angle branches) and large motions can void
// it; so a few numeric factorizations, each with its own pivot sequence, are kept
// (kCachedStructures): factorize() refactorizes with the one in use, else with the others, and
// keeps the first whose reciprocal pivot ratio (klu_rcond, O(n)) is still at least a tenth of its
// value at that sequence's full factorization or, failing that, whose reciprocal pivot growth
// (klu_rgrowth, O(nnz)) is at least 10⁻³ or half of what the full factorization reached. Only
// when none qualifies does it pay a full factorization with pivoting, which allocates;
// fullFactorizations() counts them.
#include <memory>
#include <utility>
#include <vector>

namespace mbobs::detail {

class SparseLu {
public:
  /// `entries`: (row, col) pairs of an n×n pattern, no repeats.
  SparseLu(int n, const std::vector<std::pair<int, int>>& entries);
  ~SparseLu();
  SparseLu(const SparseLu&) = delete;
  SparseLu& operator=(const SparseLu&) = delete;

  int size() const { return n_; }
  /// Position in values() of entry (row, col); −1 if not in the pattern.
  int slot(int row, int col) const;
  double* values() { return values_.data(); }
  int entryCount() const { return static_cast<int>(values_.size()); }

  /// Numeric factorization of the current values. Returns min |u_ii| / max |u_ii| of the
  /// (row-scaled) factor; throws NumericalError if the matrix is singular.
  double factorize();
  /// Allocates one numeric factorization now, by factorizing the identity (the pattern must hold
  /// the diagonal; values() are zeroed), and keeps its pivot sequence, the diagonal, for the
  /// next factorize(): if that matrix's pivot growth is acceptable on it, the sequence is kept
  /// and judged from then on against that matrix, as after a full factorization, with no
  /// allocation. For matrices whose diagonal pivots are stable (a tangent matrix dominated by its
  /// symmetric positive definite part), so that the first step of a run allocates nothing.
  void prepareDiagonalPivots();
  /// b ← A⁻¹ b and b ← A⁻ᵀ b, in place (n entries).
  void solve(double* b) const;
  void solveTransposed(double* b) const;

  long fullFactorizations() const { return fullFactorizations_; }
  long refactorizations() const { return refactorizations_; }

  static constexpr int kCachedStructures = 4;

private:
  struct Klu;
  int n_;
  std::vector<int> columnStart_, rowIndex_;
  std::vector<double> values_;
  std::unique_ptr<Klu> klu_;
  long fullFactorizations_ = 0, refactorizations_ = 0;
};

}  // namespace mbobs::detail

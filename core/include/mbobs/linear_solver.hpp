#pragma once
/// The seam between formulations and linear algebra: a square system factorized once and
/// solved many times. The dense path (LU with partial pivoting, as the reference's MATLAB `\`)
/// serves the linkages; the sparse path (a symmetric positive definite matrix on a fixed pattern,
/// Cholesky by CHOLMOD) serves large models.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mbobs/model.hpp"

namespace mbobs {

class MBOBS_VISIBLE LinearSolver {
public:
  virtual ~LinearSolver();
  virtual std::string name() const = 0;
  /// Factorize A (n×n). Throws NumericalError if A is singular to working precision.
  virtual void factorize(ConstMatrixRef A) = 0;
  /// x = A⁻¹ b with the last factorization; x and b may not alias.
  virtual void solve(ConstVectorRef b, VectorRef x) const = 0;
};

/// Which linear algebra ALI3-P (tangent matrix) and the kinematics (dependent block Φd of the
/// constraint Jacobian) use: dense LU, the sparse path (CHOLMOD for the tangent matrix, KLU for
/// Φd), or automatic. Experiment files spell them "dense", "sparse", "auto".
enum class LinearSolverChoice { dense, sparse, automatic };

/// Automatic choice: the sparse path for a model that provides its sparse structure
/// (Model::hasSparseStructure) and has at least this many coordinates; dense otherwise (so
/// always dense on the linkages, whose sparse structure is the dense default). Measured by
/// bench_scaling (docs/performance.md, 2026-12-22): at N = 2 (n = 5 and 6, the smallest chains)
/// the dense path is as fast or faster since its own small-matrix kernels (one ALI3-P step on
/// the pendulum chain 1.60 against 1.80 µs, errorEKF on the closed chain 2.61 against 2.88), from
/// N = 4 (n = 9 and 12) the sparse one is ×1.4–1.5 faster, and the gap widens with n (×40–50 at
/// n ≈ 130). Until 2026-12-22 the threshold was 5, when the sparse path won already at N = 2.
inline constexpr int kSparseCoordinateThreshold = 7;

/// Whether `choice` means the sparse path for `model`.
MBOBS_VISIBLE bool usesSparsePath(const Model& model, LinearSolverChoice choice);
/// "dense" | "sparse" | "auto"; throws InputError listing them for anything else.
MBOBS_VISIBLE LinearSolverChoice parseLinearSolverChoice(const std::string& name);
MBOBS_VISIBLE std::string linearSolverChoiceName(LinearSolverChoice choice);

/// Dense LU with partial pivoting, storage for size n allocated once here.
MBOBS_VISIBLE std::unique_ptr<LinearSolver> makeDenseLu(int n);

/// A sparse symmetric positive definite matrix on a fixed pattern, factorized by Cholesky.
/// Construction does the symbolic work once: the fill-reducing ordering and the structure of
/// the factor. Then, for every new set of values: write them into values() (one per stored
/// entry, see slot()), factorize() (numeric only) and solve() as often as needed.
class MBOBS_VISIBLE SparseSpdSolver {
public:
  virtual ~SparseSpdSolver();
  virtual std::string name() const = 0;
  virtual int size() const = 0;
  /// Number of stored entries (one triangle, the diagonal included).
  virtual int entryCount() const = 0;
  /// Position in values() of entry (i, j), the same as of (j, i); −1 if not in the pattern.
  virtual int slot(int i, int j) const = 0;
  /// The entry values (entryCount()), to be filled before factorize().
  virtual double* values() = 0;
  /// Numeric factorization of the current values. Throws NumericalError if the matrix is not
  /// positive definite.
  virtual void factorize() = 0;
  /// x = A⁻¹ b with the last factorization; x and b may alias.
  virtual void solve(ConstVectorRef b, VectorRef x) = 0;

  struct Statistics {
    bool supernodal = false;   ///< supernodal LLᵀ (else simplicial LDLᵀ)
    double factorEntries = 0;  ///< non-zeros of the factor
    double flops = 0;          ///< floating-point operations of one numeric factorization
  };
  virtual Statistics statistics() const = 0;
};

/// CHOLMOD (SuiteSparse) on the symmetric pattern given by `entries` ((row, col) pairs of an
/// n×n matrix, either triangle or both, repeats allowed; the diagonal is always included).
/// The fill-reducing ordering (AMD, or METIS where CHOLMOD prefers it) is computed once here
/// and applied by this object, so that the numeric factorization runs on a matrix stored
/// already permuted and copies nothing; CHOLMOD chooses supernodal or simplicial.
MBOBS_VISIBLE std::unique_ptr<SparseSpdSolver> makeCholmodSolver(
    int n, const std::vector<std::pair<int, int>>& entries);

}  // namespace mbobs

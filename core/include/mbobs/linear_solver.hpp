#pragma once
/// The seam between formulations and linear algebra: a square system factorized once and
/// solved many times. The dense path (LU with partial pivoting, as the reference's MATLAB `\`)
/// serves the linkages; a sparse CHOLMOD path plugs in here for the vehicle.
#include <memory>
#include <string>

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

/// Dense LU with partial pivoting, storage for size n allocated once here.
MBOBS_VISIBLE std::unique_ptr<LinearSolver> makeDenseLu(int n);

}  // namespace mbobs

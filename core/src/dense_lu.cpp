#include <cmath>

#include <Eigen/LU>

#include "mbobs/linear_solver.hpp"

namespace mbobs {

LinearSolver::~LinearSolver() = default;

namespace {
class DenseLu final : public LinearSolver {
public:
  explicit DenseLu(int n) : lu_(n) {}
  std::string name() const override { return "dense-lu"; }
  void factorize(ConstMatrixRef A) override {
    lu_.compute(A);
    const auto pivots = lu_.matrixLU().diagonal().cwiseAbs();
    const double largest = pivots.maxCoeff();
    if (!(pivots.minCoeff() > 1e-15 * largest) || !std::isfinite(largest))
      throw NumericalError("dense LU: the matrix is singular or not finite");
  }
  void solve(ConstVectorRef b, VectorRef x) const override { x.noalias() = lu_.solve(b); }

private:
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};
}  // namespace

std::unique_ptr<LinearSolver> makeDenseLu(int n) { return std::make_unique<DenseLu>(n); }

}  // namespace mbobs

#include "lu_factorization.hpp"
#include "mbobs/linear_solver.hpp"

namespace mbobs {

LinearSolver::~LinearSolver() = default;

namespace {
class DenseLu final : public LinearSolver {
public:
  explicit DenseLu(int n) : lu_(n) {}
  std::string name() const override { return "dense-lu"; }
  void factorize(ConstMatrixRef A) override {
    if (!lu_.factorize(A, 1e-15)) throw NumericalError("dense LU: the matrix is singular or not finite");
  }
  void solve(ConstVectorRef b, VectorRef x) const override { lu_.solve(b, x); }

private:
  detail::LuFactorization lu_;
};
}  // namespace

std::unique_ptr<LinearSolver> makeDenseLu(int n) { return std::make_unique<DenseLu>(n); }

}  // namespace mbobs

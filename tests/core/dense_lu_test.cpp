// The dense LU behind the dense path (ALI3-P's tangent matrix, the kinematics' Φd): at every
// size, through the unrolled kernels (n ≤ 8), the run-time-size kernel (9–16) and Eigen's blocked
// factorization above, solves are backward stable on random and penalty-conditioned matrices,
// need the row interchanges where the leading entry is zero, and singular or non-finite
// matrices are refused.
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "mbobs/error.hpp"
#include "mbobs/linear_solver.hpp"

namespace {

Eigen::MatrixXd randomMatrix(int rows, int cols, std::mt19937& rng) {
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  Eigen::MatrixXd A(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) A(i, j) = value(rng);
  return A;
}

// ‖A x − b‖ / (‖A‖ ‖x‖): a few ε for a backward-stable solve.
double backwardError(const Eigen::MatrixXd& A, const Eigen::VectorXd& x, const Eigen::VectorXd& b) {
  return (A * x - b).norm() / (A.norm() * x.norm());
}

}  // namespace

TEST_CASE("dense LU: backward-stable solves at every size, through each kernel", "[core][dense]") {
  std::mt19937 rng(7);
  const double eps = std::numeric_limits<double>::epsilon();
  for (int n = 1; n <= 24; ++n) {
    auto solver = mbobs::makeDenseLu(n);
    double worst = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
      // A general matrix, and one shaped like ALI3-P's tangent: M + α Φqᵀ Φq with α = 1e9.
      const Eigen::MatrixXd general = randomMatrix(n, n, rng);
      const Eigen::MatrixXd J = randomMatrix(n / 2 + 1, n, rng);
      const Eigen::MatrixXd M = randomMatrix(n, n, rng);
      const Eigen::MatrixXd penalty = M * M.transpose() + Eigen::MatrixXd::Identity(n, n) + 1e9 * J.transpose() * J;
      for (const Eigen::MatrixXd* A : {&general, &penalty}) {
        const Eigen::VectorXd b = randomMatrix(n, 1, rng);
        Eigen::VectorXd x(n);
        solver->factorize(*A);
        solver->solve(b, x);
        worst = std::max(worst, backwardError(*A, x, b));
        // The same factorization serves a second right-hand side, in place.
        Eigen::VectorXd y = randomMatrix(n, 1, rng);
        const Eigen::VectorXd c = y;
        solver->solve(y, y);
        worst = std::max(worst, backwardError(*A, y, c));
      }
    }
    INFO("n = " << n);
    CHECK(worst <= 20.0 * n * eps);
  }
}

TEST_CASE("dense LU: interchanges rows where the leading entry is zero", "[core][dense]") {
  for (int n : {2, 5, 12, 20}) {
    // A permuted identity times a well-conditioned upper triangle: no leading entry is usable
    // without interchanges.
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = i; j < n; ++j) A((i + 1) % n, j) = 1.0 + 0.1 * (j - i);
    }
    REQUIRE(A(0, 0) == 0.0);
    auto solver = mbobs::makeDenseLu(n);
    solver->factorize(A);
    const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
    Eigen::VectorXd solved(n);
    solver->solve(A * x, solved);
    INFO("n = " << n);
    CHECK((solved - x).lpNorm<Eigen::Infinity>() <= 1e-13);
  }
}

TEST_CASE("dense LU: singular and non-finite matrices are a NumericalError", "[core][dense]") {
  for (int n : {1, 4, 12, 20}) {
    INFO("n = " << n);
    auto solver = mbobs::makeDenseLu(n);
    std::mt19937 rng(11);
    Eigen::MatrixXd A = randomMatrix(n, n, rng);
    if (n > 1) A.col(n - 1) = A.col(0) * 2.0;  // rank n − 1
    else A(0, 0) = 0.0;
    CHECK_THROWS_AS(solver->factorize(A), mbobs::NumericalError);
    A = randomMatrix(n, n, rng);
    A(n - 1, 0) = std::numeric_limits<double>::quiet_NaN();  // below the first pivot
    CHECK_THROWS_AS(solver->factorize(A), mbobs::NumericalError);
    A(n - 1, 0) = std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(solver->factorize(A), mbobs::NumericalError);
    A(n - 1, 0) = 0.5;
    CHECK_NOTHROW(solver->factorize(A));
  }
}

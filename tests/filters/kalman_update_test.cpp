// The shared Kalman pieces the filters' steps run on: the positive-definiteness test (plain loops
// up to 32 states, Eigen's LLT above) agrees with LLT on every size, refuses indefinite matrices,
// and refuses non-finite ones wherever the bad entry sits in the lower triangle (which LLT alone
// does not), and the update with one
// reading (the scalar path) is the textbook K = P hᵀ / (h P hᵀ + σ²) to rounding.
#include <limits>
#include <random>

#include <Eigen/Cholesky>
#include <catch2/catch.hpp>

#include "kalman_update.hpp"

namespace {

Eigen::MatrixXd randomSpd(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  Eigen::MatrixXd A(n, n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) A(i, j) = value(rng);
  Eigen::MatrixXd P = A * A.transpose();
  P.diagonal().array() += 1e-3;
  return P;
}

bool lltAccepts(const Eigen::MatrixXd& P) { return Eigen::LLT<Eigen::MatrixXd>(P).info() == Eigen::Success; }

}  // namespace

TEST_CASE("isPositiveDefinite agrees with LLT at every size, on both sides of the plain-loop limit",
          "[filters][kalman]") {
  std::mt19937 rng(11);
  for (int n = 1; n <= 40; ++n) {
    INFO("n = " << n);
    Eigen::MatrixXd scratch(n, n);
    const Eigen::MatrixXd P = randomSpd(n, rng);
    CHECK(mbobs::filters::isPositiveDefinite(P, scratch));
    // Indefinite: one eigenvalue pushed below zero.
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(P);
    Eigen::VectorXd values = eigen.eigenvalues();
    values[n / 2] = -1e-2;
    const Eigen::MatrixXd indefinite = eigen.eigenvectors() * values.asDiagonal() * eigen.eigenvectors().transpose();
    REQUIRE_FALSE(lltAccepts(indefinite));
    CHECK_FALSE(mbobs::filters::isPositiveDefinite(indefinite, scratch));
    // A NaN or Inf anywhere in the lower triangle, the last row and the diagonal included (LLT
    // itself accepts a NaN: its pivot test x ≤ 0 is false for it).
    for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
      for (const auto& [i, j] : {std::pair<int, int>{n - 1, 0}, {n - 1, n - 1}, {n / 2, n / 3}}) {
        Eigen::MatrixXd poisoned = P;
        poisoned(i, j) = poisoned(j, i) = bad;
        CHECK_FALSE(mbobs::filters::isPositiveDefinite(poisoned, scratch));
      }
  }
}

TEST_CASE("KalmanUpdate with one reading is the textbook scalar update", "[filters][kalman]") {
  std::mt19937 rng(5);
  for (int n : {2, 4, 28}) {
    const Eigen::MatrixXd P0 = randomSpd(n, rng);
    const int channels = 3;
    Eigen::MatrixXd H = Eigen::MatrixXd::Random(channels, n);
    H(1, 0) = 0.0;  // an entry the reading does not see
    const Eigen::VectorXd innovation = Eigen::VectorXd::Random(channels);
    const Eigen::VectorXd variance = Eigen::VectorXd::Constant(channels, 0.3);
    Eigen::Array<bool, Eigen::Dynamic, 1> available = Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(channels, false);
    available[1] = true;  // the second channel alone: its row is read in place
    mbobs::filters::KalmanUpdate update(n, channels);
    Eigen::MatrixXd P = P0;
    Eigen::VectorXd dx(n);
    mbobs::FilterHealth health;
    REQUIRE(update.apply(P, H, innovation, variance, available, dx, health) == 1);
    const Eigen::RowVectorXd h = H.row(1);
    const double s = (h * P0 * h.transpose())(0, 0) + variance[1];
    const Eigen::VectorXd K = P0 * h.transpose() / s;
    const Eigen::MatrixXd expectedP = P0 - K * h * P0;
    CHECK((dx - K * innovation[1]).norm() <= 1e-13 * (K * innovation[1]).norm());
    CHECK((P - expectedP).norm() <= 1e-13 * P0.norm());
    CHECK(std::abs(update.nis() - innovation[1] * innovation[1] / s) <= 1e-13 * update.nis());
    CHECK(health.updates == 1);
  }
}

TEST_CASE("KalmanUpdate in batch is the textbook update, through the plain loops and through Eigen",
          "[filters][kalman]") {
  std::mt19937 rng(9);
  // (states, readings): plain loops up to 8 readings on up to 32 states, Eigen beyond either.
  for (const auto& [n, channels] : {std::pair<int, int>{4, 2}, {28, 6}, {28, 12}, {40, 3}}) {
    INFO("states " << n << ", readings " << channels);
    const Eigen::MatrixXd P0 = randomSpd(n, rng);
    const Eigen::MatrixXd H = Eigen::MatrixXd::Random(channels + 1, n);
    const Eigen::VectorXd innovation = Eigen::VectorXd::Random(channels + 1);
    Eigen::VectorXd variance(channels + 1);
    for (int c = 0; c <= channels; ++c) variance[c] = 0.1 + 0.05 * c;
    Eigen::Array<bool, Eigen::Dynamic, 1> available = Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(channels + 1, true);
    available[0] = false;  // the first channel has no reading
    mbobs::filters::KalmanUpdate update(n, channels + 1);
    Eigen::MatrixXd P = P0;
    Eigen::VectorXd dx(n);
    mbobs::FilterHealth health;
    REQUIRE(update.apply(P, H, innovation, variance, available, dx, health) == channels);
    const Eigen::MatrixXd Hk = H.bottomRows(channels);
    const Eigen::VectorXd nu = innovation.tail(channels);
    const Eigen::MatrixXd S = Hk * P0 * Hk.transpose() + Eigen::MatrixXd(variance.tail(channels).asDiagonal());
    const Eigen::MatrixXd K = P0 * Hk.transpose() * S.inverse();
    CHECK((dx - K * nu).norm() <= 1e-11 * (K * nu).norm());
    CHECK((P - (P0 - K * Hk * P0)).norm() <= 1e-11 * P0.norm());
    const double nis = nu.dot(S.ldlt().solve(nu));
    CHECK(std::abs(update.nis() - nis) <= 1e-11 * nis);
    CHECK((P - P.transpose()).norm() == 0.0);
  }
}

TEST_CASE("KalmanUpdate refuses a NaN covariance on every path, leaving P and δx alone", "[filters][kalman]") {
  std::mt19937 rng(3);
  // (states, readings): the scalar path, the plain batch, and Eigen's batch (LLT alone would
  // accept the NaN: its pivot test x ≤ 0 is false for it).
  for (const auto& [n, channels] : {std::pair<int, int>{4, 1}, {4, 3}, {28, 12}, {40, 2}}) {
    INFO("states " << n << ", readings " << channels);
    Eigen::MatrixXd P = randomSpd(n, rng);
    P(n - 1, n - 2) = P(n - 2, n - 1) = std::numeric_limits<double>::quiet_NaN();
    const Eigen::MatrixXd before = P;
    const Eigen::MatrixXd H = Eigen::MatrixXd::Random(channels, n);
    const Eigen::VectorXd innovation = Eigen::VectorXd::Random(channels);
    const Eigen::VectorXd variance = Eigen::VectorXd::Constant(channels, 0.2);
    const Eigen::Array<bool, Eigen::Dynamic, 1> available = Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(channels, true);
    mbobs::filters::KalmanUpdate update(n, channels);
    Eigen::VectorXd dx = Eigen::VectorXd::Constant(n, 5.0);
    mbobs::FilterHealth health;
    CHECK(update.apply(P, H, innovation, variance, available, dx, health) == 0);
    CHECK(health.notPositiveDefinite == 1);
    CHECK(health.updates == 0);
    CHECK(dx.isZero(0.0));
    CHECK(P.cwiseEqual(before).count() == before.size() - 2);  // the two NaN compare unequal to themselves
  }
}

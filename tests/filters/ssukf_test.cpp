#include <catch2/catch.hpp>

#include <Eigen/Cholesky>

#include "mbobs/error.hpp"
#include "protocol.hpp"
#include "sigma_point_set.hpp"
#include "ssukf.hpp"
#include "ukf.hpp"

namespace {

std::unique_ptr<mbobs::Filter> makeSsukf() { return std::make_unique<mbobs::filters::Ssukf>(); }
std::unique_ptr<mbobs::Filter> makeUkfForSsukf() { return std::make_unique<mbobs::filters::Ukf>(); }

/// Σ w_m X_j and Σ w_c (X_j − x̄)(X_j − x̄)ᵀ of a drawn set.
void setMoments(const mbobs::filters::SigmaPointSet& set, const Eigen::MatrixXd& sigma, Eigen::VectorXd& mean,
             Eigen::MatrixXd& covariance) {
  mean = sigma * set.meanWeights();
  const Eigen::MatrixXd dev = sigma.colwise() - mean;
  covariance = dev * set.covarianceWeights().asDiagonal() * dev.transpose();
}

}  // namespace

TEST_CASE("The spherical simplex set: L + 2 points with the mean and covariance of N(x, P)",
          "[filters][SSUKF]") {
  for (const int L : {1, 2, 5, 28})
    for (const double w0 : {0.0, 0.5}) {
      INFO("L " << L << " W0 " << w0);
      const mbobs::filters::SphericalSimplexSigmaPoints unit(L, 1.0, 0.0, w0);
      REQUIRE(unit.count() == L + 2);
      const Eigen::MatrixXd& chi = unit.unitPoints();
      // Unscaled: zero mean and identity covariance under the weights (Julier 2003).
      CHECK((chi * unit.meanWeights()).norm() < 1e-12);
      const Eigen::MatrixXd second = chi * unit.meanWeights().asDiagonal() * chi.transpose();
      CHECK((second - Eigen::MatrixXd::Identity(L, L)).norm() < 1e-12);
      // Every point but the central one on the same sphere, of radius √(L/((L+1)W)).
      const double W = (1.0 - w0) / (L + 1);
      for (int i = 1; i <= L + 1; ++i) CHECK(chi.col(i).norm() == Approx(std::sqrt(L / ((L + 1) * W))));
      CHECK(unit.meanWeights().sum() == Approx(1.0).epsilon(1e-12));

      // Scaled by α as the filter draws them: the same mean and covariance for any P = S Sᵀ.
      const mbobs::filters::SphericalSimplexSigmaPoints set(L, 1e-2, 2.0, w0);
      Eigen::MatrixXd A = Eigen::MatrixXd::Random(L, L);
      const Eigen::MatrixXd P = A * A.transpose() + Eigen::MatrixXd::Identity(L, L);
      const Eigen::MatrixXd S = P.llt().matrixL();
      const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(L, -1.0, 2.0);
      Eigen::MatrixXd sigma(L, L + 2);
      set.draw(x, S, sigma);
      CHECK(sigma.col(0) == x);
      Eigen::VectorXd mean;
      Eigen::MatrixXd covariance;
      setMoments(set, sigma, mean, covariance);
      CHECK((mean - x).norm() < 1e-9 * x.norm());
      // The central covariance weight adds (β − α²)·(x̄ − x)(x̄ − x)ᵀ, zero here (linear).
      CHECK((covariance - P).norm() < 1e-8 * P.norm());
    }
}

TEST_CASE("The symmetric set reproduces the UKF's mean and covariance", "[filters][SSUKF][UKF]") {
  const int L = 4;
  const mbobs::filters::SymmetricSigmaPoints set(L, 0.5, 2.0, 1.0);
  REQUIRE(set.count() == 2 * L + 1);
  Eigen::MatrixXd A = Eigen::MatrixXd::Random(L, L);
  const Eigen::MatrixXd P = A * A.transpose() + Eigen::MatrixXd::Identity(L, L);
  const Eigen::MatrixXd S = P.llt().matrixL();
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(L, 0.3);
  Eigen::MatrixXd sigma(L, 2 * L + 1);
  set.draw(x, S, sigma);
  Eigen::VectorXd mean;
  Eigen::MatrixXd covariance;
  setMoments(set, sigma, mean, covariance);
  CHECK((mean - x).norm() < 1e-12);
  CHECK((covariance - P).norm() < 1e-10 * P.norm());
}

TEST_CASE("SSUKF tracks the linkages within 10 % of UKF's accuracy", "[filters][SSUKF]") {
  for (const auto& [model, sensors] : {std::pair{std::string("fourbar"), testing::kCouplerGyro},
                                       std::pair{std::string("fivebar"), testing::kCrankEncoders},
                                       std::pair{std::string("fivebar"), testing::kCouplerGyros}}) {
    testing::Protocol protocol(model, sensors);
    const auto ssukf = protocol.run(makeSsukf);
    const auto ukf = protocol.run(makeUkfForSsukf);
    WARN(testing::describe("SSUKF " + model, ssukf));
    WARN(testing::describe("UKF " + model, ukf));
    REQUIRE_FALSE(ssukf.diverged);
    CHECK(ssukf.filter.meanPosition() < 0.1 * ssukf.uncorrected.meanPosition());
    CHECK(ssukf.filter.meanPosition() < 1.1 * ukf.filter.meanPosition());
    CHECK(ssukf.health.notPositiveDefinite == 0);
  }
}

TEST_CASE("SSUKF gives the same estimate, to the bit, on any number of threads", "[filters][SSUKF]") {
  testing::Protocol protocol("fivebar", testing::kCouplerGyros, 10, 1.0);
  const auto one = protocol.run(makeSsukf, {{"threads", 1}}, true);
  for (const int threads : {2, 3}) {
    const auto many = protocol.run(makeSsukf, {{"threads", threads}}, true);
    INFO(threads << " threads");
    REQUIRE_FALSE(many.diverged);
    CHECK(many.q == one.q);
    CHECK(many.qp == one.qp);
  }
}

TEST_CASE("SSUKF and UKF refuse bad set options and excluded DOFs with their key", "[filters][SSUKF]") {
  testing::Protocol protocol("fivebar", testing::kCrankEncoders, 10, 0.1);
  CHECK_THROWS_WITH(protocol.run(makeSsukf, {{"central_weight", 1.0}}),
                    Catch::Contains("central_weight: expected a number in [0, 1), got 1"));
  CHECK_THROWS_WITH(protocol.run(makeSsukf, {{"threads", 0}}), Catch::Contains("threads: expected 1 to 64, got 0"));
  CHECK_THROWS_AS(protocol.run(makeSsukf, {{"kappa", 0.0}}), mbobs::InputError);  // UKF's key only
  CHECK_THROWS_WITH(protocol.run(makeUkfForSsukf, {{"excluded_dofs", {"x9"}}}), Catch::Contains("excluded_dofs/0"));
  const auto names = protocol.filterModel->coordinateNames();
  std::vector<std::string> all;
  for (const int i : protocol.filterModel->independentIndices()) all.push_back(names[static_cast<std::size_t>(i)]);
  CHECK_THROWS_WITH(protocol.run(makeSsukf, {{"excluded_dofs", all}}), Catch::Contains("every DOF is excluded"));
}

TEST_CASE("A sigma-point filter without an excluded DOF in its state: that DOF follows the dynamics",
          "[filters][SSUKF][UKF]") {
  // Five-bar, encoders on both cranks: excluding crank 2 leaves a 2-state filter on crank 1,
  // whose reading keeps it; crank 2 then follows the model alone.
  testing::Protocol protocol("fivebar", testing::kCrankEncoders);
  const auto names = protocol.filterModel->coordinateNames();
  const std::string second = names[static_cast<std::size_t>(protocol.filterModel->independentIndices()[1])];
  for (const auto& make : {makeUkfForSsukf, makeSsukf}) {
    const auto full = protocol.run(make);
    const auto reduced = protocol.run(make, {{"excluded_dofs", {second}}});
    REQUIRE_FALSE(reduced.diverged);
    auto filter = make();
    auto setup = protocol.setup;
    setup.parameters = {{"excluded_dofs", {second}}};
    filter->initialize(setup);
    CHECK(filter->covariance().rows() == 2);
    CHECK(filter->layout().position[1] == -1);
    CHECK(filter->layout().velocity[0] == 1);
    // Crank 1 still tracks; the full filter does better overall, since crank 2 is measured.
    CHECK(reduced.filter.position[0] < 0.1 * reduced.uncorrected.position[0]);
    CHECK(full.filter.meanPosition() < reduced.filter.meanPosition());
  }
}

#include <catch2/catch.hpp>

#include "batch_mrf.hpp"
#include "error_ekf.hpp"
#include "mbobs/error.hpp"
#include "protocol.hpp"
#include "seed_checks.hpp"

namespace {

std::unique_ptr<mbobs::Filter> makeBatchMrf() { return std::make_unique<mbobs::filters::BatchMrf>(); }

}  // namespace

TEST_CASE("BatchMRF: its Jacobian against finite differences", "[filters][BatchMRF]") {
  for (const auto& [model, sensors] :
       {std::pair{std::string("fourbar"), testing::kCouplerGyro}, std::pair{std::string("fivebar"), testing::kCrankEncoders}}) {
    INFO(model);
    testing::Protocol protocol(model, sensors, 2, 0.05);
    mbobs::filters::BatchMrf batch;
    batch.initialize(protocol.setup);
    Eigen::VectorXd x = batch.initialGuess(protocol.measurements);
    x.array() += 0.01;  // away from the simulated trajectory, so every residual is non-zero
    batch.linearise(x, protocol.measurements);
    const Eigen::MatrixXd J(batch.jacobian());
    const Eigen::VectorXd r0 = batch.residuals();
    const int f = protocol.filterModel->dofCount();
    const int width = 3 * f;
    // Rows whose Jacobian is exact: all but the dynamics rows' z and ż columns, which the
    // reference leaves out (the model acceleration is not differentiated).
    Eigen::MatrixXd numeric(J.rows(), J.cols());
    for (Eigen::Index j = 0; j < x.size(); ++j) {
      const double h = 1e-6;
      Eigen::VectorXd plus = x, minus = x;
      plus[j] += h;
      minus[j] -= h;
      batch.linearise(plus, protocol.measurements);
      const Eigen::VectorXd rp = batch.residuals();
      batch.linearise(minus, protocol.measurements);
      numeric.col(j) = (rp - batch.residuals()) / (2 * h);
    }
    double worst = 0.0;
    int compared = 0;
    for (Eigen::Index row = 0; row < J.rows(); ++row) {
      const bool dynamics = J.row(row).cwiseAbs().sum() == 1.0 && (J.row(row).array() == 1.0).count() == 1 &&
                            [&] { Eigen::Index c; J.row(row).maxCoeff(&c); return c % width >= 2 * f; }();
      for (Eigen::Index col = 0; col < J.cols(); ++col) {
        if (dynamics && col % width < 2 * f) continue;
        worst = std::max(worst, std::abs(J(row, col) - numeric(row, col)) / (1.0 + std::abs(numeric(row, col))));
        ++compared;
      }
    }
    INFO("worst relative difference " << worst << " over " << compared << " entries");
    CHECK(worst < 1e-5);
    CHECK(r0.size() > 0);
  }
}

TEST_CASE("BatchMRF tracks and is at least as accurate as errorEKF on the same runs, seeds 1..5",
          "[filters][BatchMRF]") {
  for (const auto& [model, sensors] :
       {std::pair{std::string("fourbar"), testing::kCouplerGyro}, std::pair{std::string("fivebar"), testing::kCrankEncoders}}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const testing::Protocol protocol(model, sensors, seed);
      const auto batch = protocol.run(makeBatchMrf);
      const auto filter = protocol.run([] { return std::make_unique<mbobs::filters::ErrorEkf>(); });
      const auto b = testing::describe("BatchMRF " + model + " seed " + std::to_string(seed), batch);
      WARN(b << "\n" << testing::describe("errorEKF", filter));
      INFO(b);
      CHECK(testing::tracks(batch));
      CHECK(batch.filter.meanPosition() <= filter.filter.meanPosition());
      CHECK(batch.neesDimension == 3 * protocol.filterModel->dofCount());
      CHECK(std::isfinite(batch.neesMean));
      CHECK(batch.microsecondsPerStep > 0.0);
    }
  }
}

TEST_CASE("BatchMRF from the uncorrected model (the reference's start) does not reach the four-bar's trajectory",
          "[filters][BatchMRF]") {
  // batch_mrf.hpp: the uncorrected four-bar turns the other way (7 rad off), and Gauss–Newton from
  // there with one coupler gyro stops in another minimum; the five-bar is reached.
  const testing::Protocol protocol("fourbar", testing::kCouplerGyro, 1);
  const auto batch = protocol.run(makeBatchMrf, {{"initial_guess", "uncorrected"}});
  INFO(testing::describe("BatchMRF four-bar, uncorrected start", batch));
  CHECK_FALSE(testing::tracks(batch));
  CHECK(batch.health.nonConvergedIterations == 1);
  const testing::Protocol encoders("fivebar", testing::kCrankEncoders, 1);
  const auto reached = encoders.run(makeBatchMrf, {{"initial_guess", "uncorrected"}});
  INFO(testing::describe("BatchMRF five-bar, uncorrected start", reached));
  CHECK(testing::tracks(reached));
}

TEST_CASE("BatchMRF: the same seed gives bit-identical estimates", "[filters][BatchMRF]") {
  testing::checkBitIdenticalReruns(makeBatchMrf);
}

TEST_CASE("BatchMRF: options are typed and read strictly", "[filters][BatchMRF]") {
  testing::Protocol protocol("fivebar", testing::kCrankEncoders, 10, 0.1);
  mbobs::filters::BatchMrf batch;
  auto setup = protocol.setup;
  // The demo sets transition noise on it (a bug of the reference): here an unknown key.
  setup.parameters = {{"transition_noise_zpp", 0.5}};
  CHECK_THROWS_WITH(batch.initialize(setup), Catch::Contains("transition_noise_zpp"));
  setup.parameters = {{"sigma_position", -1.0}};
  CHECK_THROWS_WITH(batch.initialize(setup), Catch::Contains("sigma_position"));
  setup.parameters = {{"max_iterations", 0}};
  CHECK_THROWS_WITH(batch.initialize(setup), Catch::Contains("max_iterations"));
  setup.parameters = nlohmann::json::object();
  batch.initialize(setup);
  CHECK(batch.resolvedParameters().at("max_iterations") == 50);
  CHECK(batch.resolvedParameters().at("initial_guess") == "DEKF");
  setup.parameters = {{"initial_guess", "errorEKF"}};
  CHECK_THROWS_WITH(batch.initialize(setup), Catch::Contains("initial_guess") && Catch::Contains("uncorrected"));
  setup.parameters = nlohmann::json::object();
  batch.initialize(setup);
  CHECK(batch.resolvedParameters().at("sigma_acceleration").get<double>() == Approx(200.0 * M_PI / 180.0));
  CHECK_THROWS_AS(batch.step(protocol.measurements[0]), mbobs::NumericalError);  // estimateAll first
  batch.estimateAll(protocol.measurements);
  CHECK(batch.iterations() >= 1);
  batch.step(protocol.measurements[0]);
  CHECK(batch.estimate().t == Approx(protocol.setup.dt));
  CHECK(batch.covariance().rows() == 6);
}

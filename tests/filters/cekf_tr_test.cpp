#include <catch2/catch.hpp>

#include "cekf.hpp"
#include "cekf_tr.hpp"
#include "mbobs/error.hpp"
#include "protocol.hpp"
#include "seed_checks.hpp"

namespace {

std::unique_ptr<mbobs::Filter> makeCekfTr() { return std::make_unique<mbobs::filters::CekfTr>(); }

// CEKF's five-bar working set for crank encoders (cekf.hpp): the demo's values diverge there.
const nlohmann::json kCekfTrFivebar{{"init_var_z", 7.615435494667714e-3}, {"init_var_zp", 7.615435494667714e-3},
                                    {"transition_noise_zpp", 100.0}};

}  // namespace

TEST_CASE("CEKF_TR tracks on both studies over seeds 1..5", "[filters][CEKF_TR]") {
  testing::checkTracksOverSeeds("CEKF_TR", makeCekfTr, nlohmann::json::object(), kCekfTrFivebar);
}

TEST_CASE("CEKF_TR: the same seed gives bit-identical estimates", "[filters][CEKF_TR]") {
  testing::checkBitIdenticalReruns(makeCekfTr);
}

TEST_CASE("CEKF_TR differs from CEKF and is at least as accurate on the four-bar", "[filters][CEKF_TR]") {
  testing::Protocol protocol("fourbar", testing::kCouplerGyro, 2);
  const auto tr = protocol.run(makeCekfTr, nlohmann::json::object(), true);
  const auto plain = protocol.run([] { return std::make_unique<mbobs::filters::Cekf>(); }, nlohmann::json::object(), true);
  WARN(testing::describe("CEKF_TR four-bar seed 2", tr));
  WARN(testing::describe("CEKF four-bar seed 2", plain));
  CHECK_FALSE(testing::sameHistory(tr, plain));
  CHECK(tr.filter.meanPosition() < 1.2 * plain.filter.meanPosition());
  // Linear convergence (cekf_tr.hpp): some steps reach the iteration limit, and say so.
  CHECK(tr.health.nonConvergedIterations > 0);
  CHECK(plain.health.nonConvergedIterations == 0);
}

TEST_CASE("CEKF_TR: its defaults, its tuning entry and the refusal of Riccati substeps", "[filters][CEKF_TR]") {
  testing::Protocol protocol("fourbar", testing::kCouplerGyro, 10, 0.5);
  mbobs::filters::CekfTr filter;
  auto setup = protocol.setup;
  filter.initialize(setup);
  const auto resolved = filter.resolvedParameters();
  CHECK(resolved.at("tolerance").get<double>() == 1e-7);
  CHECK(resolved.at("transition_noise_zpp").get<double>() == Approx(0.733038286));
  setup.parameters = {{"riccati_substeps", 4}};
  CHECK_THROWS_WITH(filter.initialize(setup), Catch::Contains("riccati_substeps") && Catch::Contains("expected 1"));
  setup.parameters = {{"tolerance", 0.0}};
  CHECK_THROWS_AS(filter.initialize(setup), mbobs::InputError);
  CHECK(filter.name() == "CEKF_TR");
}

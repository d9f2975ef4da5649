// What each filter declares tunable (mbobs tune) is what it reads: every key, set to its lower
// or its upper bound, initializes the filter and comes back in resolvedParameters() as given;
// the bounds are a positive, non-empty range (the search runs on a log scale).
#include <catch2/catch.hpp>

#include <functional>
#include <memory>
#include <set>

#include "cekf.hpp"
#include "dekf.hpp"
#include "diekf_pm.hpp"
#include "error_ekf.hpp"
#include "error_ekf_fe.hpp"
#include "protocol.hpp"
#include "sckf.hpp"
#include "ukf.hpp"

namespace {

using Make = std::function<std::unique_ptr<mbobs::Filter>()>;

template <class F>
Make maker() {
  return [] { return std::make_unique<F>(); };
}

void checkDeclaredKeys(const Make& make, std::size_t expectedKeys) {
  const testing::Protocol protocol("fourbar", testing::kCouplerGyro, 10, 0.05);
  const auto declared = make()->tunableParameters();  // before initialize()
  REQUIRE(declared.size() == expectedKeys);
  std::set<std::string> keys;
  for (const auto& p : declared) {
    INFO(make()->name() << ": " << p.key);
    CHECK(keys.insert(p.key).second);
    CHECK(p.lower > 0.0);
    CHECK(p.upper > p.lower);
    for (const double value : {p.lower, p.upper}) {
      auto setup = protocol.setup;
      setup.parameters = nlohmann::json{{p.key, value}};
      auto filter = make();
      filter->initialize(setup);
      CHECK(filter->resolvedParameters().at(p.key).get<double>() == value);
    }
  }
}

}  // namespace

TEST_CASE("every filter's tunable parameters are keys it reads, with positive bounds", "[filters][tune]") {
  checkDeclaredKeys(maker<mbobs::filters::ErrorEkf>(), 4);
  checkDeclaredKeys(maker<mbobs::filters::ErrorEkfFe>(), 4);
  checkDeclaredKeys(maker<mbobs::filters::Dekf>(), 4);
  checkDeclaredKeys(maker<mbobs::filters::Ukf>(), 4);
  checkDeclaredKeys(maker<mbobs::filters::Cekf>(), 4);
  checkDeclaredKeys(maker<mbobs::filters::Sckf>(), 5);
  checkDeclaredKeys(maker<mbobs::filters::DiekfPm>(), 5);
}

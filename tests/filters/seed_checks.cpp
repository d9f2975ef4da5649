#include "seed_checks.hpp"

#include <catch2/catch.hpp>

#include "protocol.hpp"

namespace testing {

std::pair<double, double> checkTracksOverSeeds(const std::string& label, const MakeFilter& make,
                                               const nlohmann::json& fourbarParameters,
                                               const nlohmann::json& fivebarParameters) {
  double mean[2] = {0.0, 0.0};
  int k = 0;
  for (const auto& [model, sensors, parameters] :
       {std::tuple{std::string("fourbar"), kCouplerGyro, fourbarParameters},
        std::tuple{std::string("fivebar"), kCrankEncoders, fivebarParameters}}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const Protocol protocol(model, sensors, seed);
      const auto r = protocol.run(make, parameters);
      const std::string line = describe(label + " " + model + " seed " + std::to_string(seed), r);
      WARN(line);
      INFO(line);
      CHECK(tracks(r));
      mean[k] += r.filter.meanPosition() / 5.0;
    }
    ++k;
  }
  return {mean[0], mean[1]};
}

void checkBitIdenticalReruns(const MakeFilter& make, const nlohmann::json& parameters) {
  for (const auto& [model, sensors] :
       {std::pair{std::string("fourbar"), kCouplerGyro}, std::pair{std::string("fivebar"), kCrankEncoders}}) {
    const Protocol first(model, sensors, 3, 2.0);
    const Protocol second(model, sensors, 3, 2.0);
    const auto a = first.run(make, parameters, true);
    const auto b = second.run(make, parameters, true);
    INFO(model);
    CHECK(a.q.rows() == first.groundTruth.steps() + 1);
    CHECK(sameHistory(a, b));
  }
}

}  // namespace testing

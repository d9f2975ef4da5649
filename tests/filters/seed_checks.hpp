#pragma once
// Checks every estimator of the toolbox's later set passes (DEKFprojections, CEKF_TR, DIEKFacc):
// tracking on the two studies over five seeds, and bit-identical reruns for a seed.
#include <functional>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "mbobs/filter.hpp"

namespace testing {

using MakeFilter = std::function<std::unique_ptr<mbobs::Filter>()>;

/// On the four-bar with the coupler gyroscope and on the five-bar with the crank encoders, seeds
/// 1..5 of the reference protocol, every run tracks() (position RMSE below a tenth of the
/// uncorrected model's, not diverged); the per-run figures go to the log. Returns the mean
/// position RMSE of the four-bar and of the five-bar runs.
std::pair<double, double> checkTracksOverSeeds(const std::string& label, const MakeFilter& make,
                                               const nlohmann::json& fourbarParameters = nlohmann::json::object(),
                                               const nlohmann::json& fivebarParameters = nlohmann::json::object());
/// Two protocols with the same seed (3) give the same q, q̇, q̈ histories, bit for bit, on both studies.
void checkBitIdenticalReruns(const MakeFilter& make, const nlohmann::json& parameters = nlohmann::json::object());

}  // namespace testing

#pragma once
/// CEKF_TR's parameters: CEKF's table (cekf_parameters.hpp) with the toolbox class's tolerance
/// 1e-7 (tol_dyn of mbeEstimatorCEKF_TR) as the default of "tolerance".
#include <string_view>

#include "cekf_parameters.hpp"

namespace mbobs::filters {

inline constexpr auto kCekfTrParameters = [] {
  auto table = kCekfParameters;
  for (auto& p : table)
    if (std::string_view(p.key) == "tolerance") p.fallback = "1e-07";
  return table;
}();

}  // namespace mbobs::filters

#pragma once
/// errorEKF_EJ's and Direct_eEKF_FJ's parameters as they describe them: errorEKF's table
/// (error_ekf_parameters.hpp) with "transition" fixed to "exact" (any other value is refused).
#include <string_view>

#include "error_ekf_parameters.hpp"

namespace mbobs::filters {

inline constexpr auto kErrorEkfEjParameters = [] {
  auto table = kErrorEkfParameters;
  for (auto& p : table)
    if (std::string_view(p.key) == "transition") {
      p.fallback = "\"exact\"";
      p.meaning = "fixed to exact (the others are refused): the exact matrix-R Jacobian at the previous "
                  "corrected estimate, every step";
    }
  return table;
}();

}  // namespace mbobs::filters

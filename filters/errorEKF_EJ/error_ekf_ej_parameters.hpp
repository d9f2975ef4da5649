#pragma once
/// errorEKF_EJ's and Direct_eEKF_FJ's parameters as they describe them: errorEKF's table
/// (error_ekf_parameters.hpp) with "transition" fixed to "exact" (any other value is refused).
#include "error_ekf_parameters.hpp"

namespace mbobs::filters {

inline constexpr auto kErrorEkfEjParameters =
    withDefault(kErrorEkfParameters, "transition", "\"exact\"",
                "fixed to exact (the others are refused): the exact matrix-R Jacobian at the previous "
                "corrected estimate, every step");

}  // namespace mbobs::filters

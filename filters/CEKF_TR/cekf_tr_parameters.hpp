#pragma once
/// CEKF_TR's parameters: CEKF's table (cekf_parameters.hpp) with the toolbox class's tolerance
/// 1e-7 (tol_dyn of mbeEstimatorCEKF_TR) as the default of "tolerance".
#include "cekf_parameters.hpp"

namespace mbobs::filters {

inline constexpr auto kCekfTrParameters =
    withDefault(kCekfParameters, "tolerance", "1e-07", "Newton stopping tolerance of the trapezoidal step and Riccati");

}  // namespace mbobs::filters

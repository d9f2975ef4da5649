#pragma once
/// errorEKF_EJ's and Direct_eEKF_FJ's parameters as they describe them: errorEKF's table
/// (error_ekf_parameters.hpp) with "transition" fixed to "exact" (any other value is refused), so
/// no DOF excluded.
#include "error_ekf_parameters.hpp"

namespace mbobs::filters {

inline constexpr auto kErrorEkfEjParameters = withDefault(
    withDefault(withDefault(kErrorEkfParameters, "transition", "\"exact\"",
                            "fixed to exact (the others are refused): the exact matrix-R Jacobian at the "
                            "previous corrected estimate, every step"),
                "excluded_dofs", "[]",
                "none (any is refused): the exact Jacobian couples every DOF, so every DOF is estimated"),
    "quasi_static_dofs", "[]", "none (any is refused): they need excluded DOFs");

}  // namespace mbobs::filters

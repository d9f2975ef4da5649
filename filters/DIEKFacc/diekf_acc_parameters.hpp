#pragma once
/// DIEKFacc's parameters, declared once (mbobs/parameters.hpp): DiekfAccOptions::read reads against
/// this table and the plugin's descriptor describes it. docs/filters.md explains each.
#include "noise_declarations.hpp"

namespace mbobs::filters {

inline constexpr auto kDiekfAccParameters = std::to_array<ParameterDeclaration>({
    {"init_var_z", PT::nonNegative, "[z]^2", "", "", "initial variance (P0) of the DOFs' positions"},
    {"init_var_zp", PT::nonNegative, "[z]^2/s^2", "", "", "initial variance (P0) of the DOFs' velocities"},
    {"init_var_zpp", PT::nonNegative, "[z]^2/s^4", "", "", "initial variance (P0) of the DOFs' accelerations"},
    {"transition_noise_z", PT::nonNegative, "[z]^2/s", "", "", "plant noise of the positions, times dt a step"},
    {"transition_noise_zp", PT::nonNegative, "[z]^2/s^3", "", "", "plant noise of the velocities, times dt a step"},
    {"transition_noise_zpp", PT::nonNegative, "[z]^2/s^5", "", "", "plant noise of the accelerations, times dt a step"},
    {"acceleration_sensor_std", PT::positive, "[z]/s^2", "0.017453292519943295", "",
     "standard deviation of the virtual acceleration sensor (the matrix-R z̈)"},
    {"max_iterations", PT::integer, "", "100", "≥ 1", "iterated-EKF passes per step"},
    {"iteration_tolerance", PT::positive, "‖ΔX‖₂ (state units)", "0.001", "", "stop the iterations below it"},
    {"virtual_sensor_without_readings", PT::boolean, "", "true", "",
     "apply the virtual acceleration sensor at steps without readings (false: the toolbox's)"},
});

}  // namespace mbobs::filters

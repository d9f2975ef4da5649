#pragma once
/// errorEKF_shaping's parameters: errorEKF_FE's table and the shaping filter's keys
/// (shaped_plant_noise.hpp), declared once (mbobs/parameters.hpp).
#include "error_ekf_fe_parameters.hpp"

namespace mbobs::filters {

inline constexpr auto kErrorEkfShapingParameters = joined(kErrorEkfFeParameters, std::to_array<ParameterDeclaration>({
    {"shaping_noise_zpp", PT::any, "[z]^2/s^4 per step", "", "a number ≥ 0, or {\"<DOF>\": number, \"default\": number}",
     "variance driving the coloured noise state of each DOF's acceleration error (per mechanism: the tuning table)"},
    {"init_var_w", PT::nonNegative, "[z]^2/s^4", "0.001", "", "initial variance of the noise state"},
    {"autocorrelation_window", PT::integer, "steps", "250", "≥ 3", "window of the lag-1 autocorrelation that adapts W1"},
    {"noise_state_layout", PT::choice, "", "\"by_dof\"", "by_dof|reference",
     "W's blocks by DOF, or the toolbox's blocks of three consecutive entries"},
}));

}  // namespace mbobs::filters

#pragma once
/// DEKFprojections' parameters, declared once (mbobs/parameters.hpp): DekfProjectionsOptions::read
/// reads against this table and the plugin's descriptor describes it. docs/filters.md explains each.
#include "noise_declarations.hpp"

namespace mbobs::filters {

inline constexpr auto kDekfProjectionsParameters = std::to_array<ParameterDeclaration>({
    {"init_var_z", PT::nonNegative, "[q]^2", "", "", "initial variance (P0) of every position coordinate"},
    {"init_var_zp", PT::nonNegative, "[q]^2/s^2", "", "", "initial variance (P0) of every velocity"},
    {"init_var_zpp", PT::nonNegative, "[z]^2/s^4", "", "", "accepted, unused by this filter"},
    {"transition_noise_z", PT::nonNegative, "[q]^2/s", "", "", "plant noise of the positions, times dt a step"},
    {"transition_noise_zp", PT::nonNegative, "[q]^2/s^3", "", "", "plant noise of the velocities, times dt a step"},
    {"transition_noise_zpp", PT::nonNegative, "[z]^2/s^3", "", "", "accepted, unused by this filter"},
    {"projection", PT::choice, "", "\"joint\"", "joint|reference",
     "project the whole state with the whole P, or the toolbox's weighted projection of q then q̇"},
    {"projection_tolerance", PT::positive, "‖Φ‖₂ (constraint units)", "1e-05", "", "stop the projection below it"},
    {"max_projection_iterations", PT::integer, "", "100", "≥ 1", "projection passes per step"},
    {"projection_sensor_weight", PT::nonNegative, "1", "1000.0", "", "weight of the sensor term in the reference projection"},
    {"reference_jacobian_offset", PT::boolean, "", "false", "", "true: add the toolbox's 1e-4 to every h_q entry of the weight"},
    {"reference_fail_without_readings", PT::boolean, "", "false", "",
     "true: a step without readings fails, as in the toolbox"},
});

}  // namespace mbobs::filters

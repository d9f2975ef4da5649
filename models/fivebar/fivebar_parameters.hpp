#pragma once
/// The five-bar's parameters, declared once (mbobs/parameters.hpp): FiveBarParameters::fromJson
/// reads against this table and the plugin's descriptor describes it.
#include <array>

#include "mbobs/parameters.hpp"

namespace mbobs::models {

inline constexpr auto kFiveBarParameters = std::to_array<ParameterDeclaration>({
    {"fixed_point_A_m", ParameterType::numbers, "m", "[0.0, 0.0]", "[x, y]", "the first ground pivot"},
    {"fixed_point_B_m", ParameterType::numbers, "m", "[3.0, 0.0]", "[x, y]", "the second ground pivot"},
    {"bar_lengths_m", ParameterType::numbers, "m", "[0.5, 2.0615528128088303, 3.2015621187164243, 0.5]",
     "[LA1, L12, L23, L3B], each > 0", "the lengths of the four moving bars"},
    {"bar_masses_kg", ParameterType::numbers, "kg", "[3.0, 1.0, 2.0, 3.0]", "[mA1, m12, m23, m3B], each > 0",
     "the masses of the four moving bars (uniform rods)"},
    {"gravity_m_s2", ParameterType::number, "m/s^2", "-9.81", "", "gravity, signed along +y"},
    {"constant_torque_N_m", ParameterType::numbers, "N·m", "[0.0, 0.0]", "[on θ1, on θ2]",
     "constant torques on the two cranks"},
    {"initial_angles_rad", ParameterType::numbers, "rad", "[0.0, 3.141592653589793]", "[θ1, θ2]",
     "the cranks' initial angles"},
    {"initial_angular_velocities_rad_s", ParameterType::numbers, "rad/s", "[0.0, 0.0]", "[θ1, θ2]",
     "the cranks' initial angular velocities"},
    {"initial_point_guess_m", ParameterType::numbers, "m", "[0.5, 0.0, 0.0, 2.0, 2.5, 0.0]",
     "[x1, y1, x2, y2, x3, y3]", "the starting point of the initial position problem"},
    {"reference_phiq_times_qp_q_bug", ParameterType::boolean, "", "false", "",
     "reproduce the reference toolbox's wrong branch test in the derivative of Φq·q̇ (mbeMechModelFiveBarsBase)"},
});

}  // namespace mbobs::models

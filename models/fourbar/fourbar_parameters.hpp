#pragma once
/// The four-bar's parameters, declared once (mbobs/parameters.hpp): FourBarParameters::fromJson
/// reads against this table and the plugin's descriptor describes it.
#include <array>

#include "mbobs/parameters.hpp"

namespace mbobs::models {

inline constexpr auto kFourBarParameters = std::to_array<ParameterDeclaration>({
    {"fixed_point_A_m", ParameterType::numbers, "m", "[0.0, 0.0]", "[x, y]", "the crank's ground pivot"},
    {"fixed_point_B_m", ParameterType::numbers, "m", "[10.0, 0.0]", "[x, y]", "the rocker's ground pivot"},
    {"bar_lengths_m", ParameterType::numbers, "m", "[2.0, 8.0, 5.0]", "[crank, coupler, rocker], each > 0",
     "the lengths of the three bars"},
    {"bar_masses_kg", ParameterType::numbers, "kg", "[2.0, 8.0, 5.0]", "[crank, coupler, rocker], each > 0",
     "the masses of the three bars (uniform rods)"},
    {"gravity_m_s2", ParameterType::number, "m/s^2", "-9.81", "", "gravity, signed along +y"},
    {"crank_damping_N_m_s_rad", ParameterType::nonNegative, "N·m·s/rad", "0.0", "",
     "viscous damping at the crank joint"},
    {"constant_torque_N_m", ParameterType::number, "N·m", "0.0", "", "a constant torque on the crank"},
    {"initial_angle_rad", ParameterType::number, "rad", "1.0471975511965976", "", "the crank's initial angle (π/3)"},
    {"initial_angular_velocity_rad_s", ParameterType::number, "rad/s", "0.0", "", "the crank's initial angular velocity"},
    {"initial_point_guess_m", ParameterType::numbers, "m", "[0.0, 2.0, 10.0, 5.0]", "[x1, y1, x2, y2]",
     "the starting point of the initial position problem (picks the assembly branch)"},
});

}  // namespace mbobs::models

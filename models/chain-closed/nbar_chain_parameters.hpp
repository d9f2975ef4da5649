#pragma once
/// The closed N-bar chain's parameters, declared once (mbobs/parameters.hpp):
/// NBarChainParameters::fromJson reads against this table and the plugin's descriptor describes it.
#include <array>

#include "mbobs/parameters.hpp"

namespace mbobs::models {

inline constexpr auto kNBarChainParameters = std::to_array<ParameterDeclaration>({
    {"links", ParameterType::integer, "", "8", "from 2 to 4096", "the number of rods N"},
    {"fixed_point_m", ParameterType::numbers, "m", "[0.0, 0.0]", "[x, y]", "the first rod's ground pivot A1"},
    {"rod_lengths_m", ParameterType::any, "m", "1.0", "a number > 0, or an array of N", "the rods' lengths"},
    {"rod_masses_kg", ParameterType::any, "kg", "1.0", "a number > 0, or an array of N", "the rods' masses"},
    {"coupler_lengths_m", ParameterType::any, "m", "0.5", "a number > 0, or an array of N − 1",
     "the couplers' lengths (also the pivot spacing)"},
    {"coupler_masses_kg", ParameterType::any, "kg", "0.5", "a number > 0, or an array of N − 1",
     "the couplers' masses"},
    {"gravity_m_s2", ParameterType::number, "m/s^2", "-9.81", "", "gravity, signed along +y"},
    {"crank_damping_N_m_s_rad", ParameterType::nonNegative, "N·m·s/rad", "0.0", "", "viscous damping on θ"},
    {"constant_torque_N_m", ParameterType::number, "N·m", "0.0", "", "a constant torque on θ"},
    {"initial_angle_rad", ParameterType::number, "rad", "-1.0", "", "the initial angle θ of the rods"},
    {"initial_angular_velocity_rad_s", ParameterType::number, "rad/s", "0.0", "", "the initial angular velocity of θ"},
});

}  // namespace mbobs::models

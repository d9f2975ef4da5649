#pragma once
/// The pendulum chain's parameters, declared once (mbobs/parameters.hpp):
/// PendulumChainParameters::fromJson reads against this table and the plugin's descriptor
/// describes it.
#include <array>

#include "mbobs/parameters.hpp"

namespace mbobs::models {

inline constexpr auto kPendulumChainParameters = std::to_array<ParameterDeclaration>({
    {"links", ParameterType::integer, "", "4", "from 1 to 4096", "the number of links"},
    {"fixed_point_m", ParameterType::numbers, "m", "[0.0, 0.0]", "[x, y]", "the ground pivot"},
    {"link_lengths_m", ParameterType::any, "m", "1.0", "a number > 0, or an array of one per link",
     "the lengths of the links"},
    {"link_masses_kg", ParameterType::any, "kg", "1.0", "a number > 0, or an array of one per link",
     "the masses of the links (uniform rods)"},
    {"gravity_m_s2", ParameterType::number, "m/s^2", "-9.81", "", "gravity, signed along +y"},
    {"joint_stiffness_N_m_rad", ParameterType::nonNegative, "N·m/rad", "0.0", "",
     "torsional stiffness between consecutive links"},
    {"joint_damping_N_m_s_rad", ParameterType::nonNegative, "N·m·s/rad", "0.0", "", "viscous damping at every joint"},
    {"initial_angles_rad", ParameterType::any, "rad", "-1.2707963267948965", "a number, or an array of one per link",
     "the links' initial absolute angles (−π/2 + 0.3)"},
    {"initial_angular_velocities_rad_s", ParameterType::any, "rad/s", "0.0",
     "a number, or an array of one per link", "the links' initial angular velocities"},
});

}  // namespace mbobs::models

#pragma once
/// The single-track model's parameters, declared once (mbobs/parameters.hpp):
/// SingleTrackParameters::fromJson reads against this table and the plugin's descriptor
/// describes it. docs/single-track.md explains the model.
#include <array>

#include "mbobs/parameters.hpp"

namespace mbobs::single_track {

inline constexpr auto kSingleTrackParameters = std::to_array<ParameterDeclaration>({
    {"mass_kg", ParameterType::positive, "kg", "982.0", "", "the vehicle mass"},
    {"yaw_inertia_kg_m2", ParameterType::positive, "kg·m^2", "1605.4145166666665", "",
     "the yaw moment of inertia (m/12·(1.7² + 4.09²))"},
    {"cg_to_front_axle_m", ParameterType::positive, "m", "1.33", "", "a: centre of mass to the front axle"},
    {"cg_to_rear_axle_m", ParameterType::positive, "m", "1.07", "", "b: centre of mass to the rear axle"},
    {"front_cornering_stiffness_N_rad", ParameterType::positive, "N/rad", "70000.0", "",
     "the front axle's cornering stiffness (both tyres)"},
    {"rear_cornering_stiffness_N_rad", ParameterType::positive, "N/rad", "120000.0", "",
     "the rear axle's cornering stiffness"},
    {"slip_low_speed_m_s", ParameterType::positive, "m/s", "0.5", "", "v_low of the slip regularization"},
    {"cg_height_m", ParameterType::number, "m", "0.5", "", "the constant height of the body point"},
    {"initial_speed_m_s", ParameterType::number, "m/s", "20.0", "", "the initial speed along the heading"},
    {"initial_yaw_rate_rad_s", ParameterType::number, "rad/s", "0.0", "", "the initial yaw rate"},
    {"initial_position_m", ParameterType::numbers, "m", "[0.0, 0.0]", "[x, y]", "the initial position"},
    {"initial_yaw_rad", ParameterType::number, "rad", "0.0", "", "the initial heading"},
    {"maneuver", ParameterType::any, "", "", "a CSV file, or the object form of a time series",
     "the inputs steering_rad (road-wheel angle) and longitudinal_acceleration_m_s2 over time (absent: none)"},
    {"base_directory", ParameterType::string, "", "\"\"", "",
     "the folder relative file names are resolved against (empty: the current folder)"},
});

}  // namespace mbobs::single_track

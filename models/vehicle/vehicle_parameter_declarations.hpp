#pragma once
/// The vehicle's parameters, declared once (mbobs/parameters.hpp): VehicleParameters::fromJson
/// reads against this table and the plugin's descriptor describes it. "Per axle": one number for
/// both axles or [front, rear]. docs/vehicle.md explains the model.
#include <array>

#include "mbobs/parameters.hpp"

namespace mbobs::vehicle {

namespace declared {
using T = ParameterType;
inline constexpr const char* kPerAxle = "a number, or [front, rear]";
}  // namespace declared

inline constexpr auto kVehicleParameters = std::to_array<ParameterDeclaration>({
    {"chassis_mass_kg", declared::T::positive, "kg", "450.0", "", "the chassis mass"},
    {"chassis_inertia_kg_m2", declared::T::numbers, "kg·m^2", "[120.0, 350.0, 400.0]",
     "[Ixx, Iyy, Izz], each > 0, a real body's", "the chassis moments of inertia about its centre of mass"},
    {"chassis_inertia_products_kg_m2", declared::T::numbers, "kg·m^2", "[0.0, 0.0, 0.0]", "[∫xy, ∫xz, ∫yz dm]",
     "the chassis products of inertia (the tensor's off-diagonal entries are their negatives)"},
    {"wheelbase_m", declared::T::positive, "m", "2.0", "", "the wheelbase"},
    {"cg_to_front_axle_m", declared::T::positive, "m", "1.15", "less than the wheelbase",
     "the distance from the centre of mass to the front axle"},
    {"track_m", declared::T::any, "m", "1.3", declared::kPerAxle, "the track width"},
    {"cg_height_m", declared::T::positive, "m", "0.45", "", "the static height of the centre of mass"},
    {"wheel_radius_m", declared::T::any, "m", "0.28", declared::kPerAxle, "the unloaded wheel radius"},
    {"wheel_mass_kg", declared::T::positive, "kg", "15.0", "", "the mass of a wheel (knuckle and hub lumped in)"},
    {"wheel_spin_inertia_kg_m2", declared::T::positive, "kg·m^2", "0.5", "", "a wheel's spin inertia"},
    {"wheel_transverse_inertia_kg_m2", declared::T::positive, "kg·m^2", "0.3", "", "a wheel's transverse inertia"},
    {"suspension_stiffness_N_m", declared::T::any, "N/m", "25000.0", declared::kPerAxle, "the suspension stiffness"},
    {"suspension_damping_N_s_m", declared::T::any, "N·s/m", "2500.0", declared::kPerAxle, "the suspension damping"},
    {"suspension_preload_N", declared::T::any, "N", "", declared::kPerAxle,
     "the suspension preload (absent: the static corner load, so that the static travel is 0)"},
    {"tyre_radial_stiffness_N_m", declared::T::positive, "N/m", "150000.0", "", "the tyre's radial stiffness"},
    {"tyre_radial_damping_N_s_m", declared::T::nonNegative, "N·s/m", "200.0", "", "the tyre's radial damping"},
    {"tyre", declared::T::object, "", "{\"type\": \"magic_formula\"}", "", "the tyre model (docs/tyre.md)"},
    {"tyre_rear", declared::T::object, "", "", "", "the rear axle's tyre model (absent: the same as tyre)"},
    {"slip_low_speed_m_s", declared::T::positive, "m/s", "0.5", "", "v_low of the slip regularization"},
    {"rolling_resistance_coefficient", declared::T::nonNegative, "1", "0.015", "", "the rolling resistance coefficient"},
    {"brake_pad_friction", declared::T::nonNegative, "1", "0.4", "", "the brake pads' friction coefficient"},
    {"brake_piston_area_m2", declared::T::nonNegative, "m^2", "0.0007", "", "the brake piston area"},
    {"brake_disc_radius_m", declared::T::nonNegative, "m", "0.1", "", "the effective brake disc radius"},
    {"brake_front_share", declared::T::nonNegative, "1", "0.6", "at most 1", "the front axle's share of the brake torque"},
    {"drive_front_share", declared::T::nonNegative, "1", "0.0", "at most 1",
     "the front wheels' share of a longitudinal feed-forward's drive torque"},
    {"feedforward_slip_limit", declared::T::nonNegative, "1", "0.0", "",
     "the longitudinal slip beyond which a wheel's feed-forward torque fades out, gone at twice it (0: never)"},
    {"wheel_speed_regularization_rad_s", declared::T::positive, "rad/s", "0.5", "",
     "ω_ε of the tanh in the brakes and the rolling resistance"},
    {"air_density_kg_m3", declared::T::nonNegative, "kg/m^3", "1.2", "", "the air density"},
    {"drag_coefficient", declared::T::nonNegative, "1", "0.8", "", "the aerodynamic drag coefficient"},
    {"frontal_area_m2", declared::T::nonNegative, "m^2", "1.2", "", "the frontal area"},
    {"gravity_m_s2", declared::T::number, "m/s^2", "-9.81", "", "gravity, along z"},
    {"steering_ratio", declared::T::positive, "1", "1.0", "",
     "the maneuver's steering column divided by this is the road-wheel angle"},
    {"ackermann", declared::T::nonNegative, "1", "0.0", "at most 1", "0: parallel steer, 1: full Ackermann"},
    {"drive_torque_bias_Nm", declared::T::number, "N·m", "0.0", "",
     "added to the maneuver's drive torque (a torque-sensor bias of the true vehicle)"},
    {"maneuver", declared::T::any, "", "", "a CSV file, or the object form of a time series",
     "the inputs over time (absent: none)"},
    {"base_directory", declared::T::string, "", "\"\"", "",
     "the folder relative file names are resolved against (empty: the current folder)"},
    {"terrain", declared::T::object, "", "{\"type\": \"plane\", \"height_m\": 0.0}", "",
     "the ground (docs/terrain.md)"},
    {"initial_speed_m_s", declared::T::number, "m/s", "5.0", "", "the initial forward speed"},
    {"initial_position_m", declared::T::numbers, "m", "[0.0, 0.0]", "[x, y]", "the initial centre of mass"},
    {"initial_yaw_rad", declared::T::number, "rad", "0.0", "", "the initial heading"},
});

}  // namespace mbobs::vehicle

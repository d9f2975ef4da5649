#pragma once
/// The imu sensor's parameters, declared once (mbobs/parameters.hpp): its reading declares this
/// table and the plugin's descriptor describes it. docs/sensors.md explains the sensor.
#include <array>

#include "mbobs/parameters.hpp"

namespace mbobs::sensors {

inline constexpr auto kImuParameters = std::to_array<ParameterDeclaration>({
    {"attach", ParameterType::string, "", "", "required: a spatial body of the model",
     "the body that carries the IMU"},
    {"channels", ParameterType::any, "", "[\"acceleration\", \"angular_velocity\"]", "a name or a list of names from acceleration, angular_velocity",
     "the channel groups read"},
    {"position_m", ParameterType::numbers, "m", "[0.0, 0.0, 0.0]", "[x, y, z] in body axes",
     "the accelerometer's point on the body"},
    {"sigma_acceleration_m_s2", ParameterType::nonNegative, "m/s^2", "0.02", "",
     "the standard deviation of the acceleration readings"},
    {"sigma_angular_velocity_rad_s", ParameterType::nonNegative, "rad/s", "0.001", "",
     "the standard deviation of the angular-velocity readings"},
    {"accelerometer_bias_m_s2", ParameterType::numbers, "m/s^2", "[0.0, 0.0, 0.0]", "[x, y, z]",
     "a constant bias of the accelerometer"},
    {"gyroscope_bias_rad_s", ParameterType::numbers, "rad/s", "[0.0, 0.0, 0.0]", "[x, y, z]",
     "a constant bias of the gyroscope"},
    {"gravity_m_s2", ParameterType::nonNegative, "m/s^2", "9.81", "",
     "the magnitude of the gravity the accelerometer reads"},
    {"period_s", ParameterType::nonNegative, "s", "0.01", "",
     "the time between readings (0: every step)"},
});

}  // namespace mbobs::sensors

#pragma once
/// The accelerometer sensor's parameters, declared once (mbobs/parameters.hpp): its reading declares this
/// table and the plugin's descriptor describes it. docs/sensors.md explains the sensor.
#include <array>

#include "mbobs/parameters.hpp"

namespace mbobs::sensors {

inline constexpr auto kAccelerometerParameters = std::to_array<ParameterDeclaration>({
    {"attach", ParameterType::string, "", "", "required: a body of the model",
     "the body that carries the accelerometer"},
    {"sigma", ParameterType::nonNegative, "m/s^2", "0.05637583", "",
     "the standard deviation of the reading's noise"},
    {"period_s", ParameterType::nonNegative, "s", "0.0", "",
     "the time between readings (0: every step)"},
    {"position_m", ParameterType::numbers, "m", "[0.0, 0.0]", "[along, across] the body's first-to-second point axis",
     "the sensor's point on the body"},
    {"axis_angle_rad", ParameterType::number, "rad", "0.0", "",
     "the sensing axis, from the body's axis"},
    {"gravity_m_s2", ParameterType::numbers, "m/s^2", "[0.0, -9.81]", "[x, y]",
     "the gravity the reading includes"},
});

}  // namespace mbobs::sensors

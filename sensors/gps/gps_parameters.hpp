#pragma once
/// The gps sensor's parameters, declared once (mbobs/parameters.hpp): its reading declares this
/// table and the plugin's descriptor describes it. docs/sensors.md explains the sensor.
#include <array>

#include "mbobs/parameters.hpp"

namespace mbobs::sensors {

inline constexpr auto kGpsParameters = std::to_array<ParameterDeclaration>({
    {"attach", ParameterType::string, "", "", "required: a spatial body of the model",
     "the body that carries the antenna"},
    {"channels", ParameterType::any, "", "[\"position\", \"velocity\", \"course\"]", "a name or a list of names from position, velocity, course",
     "the channel groups read (course needs velocity)"},
    {"antenna_m", ParameterType::numbers, "m", "[0.0, 0.0, 0.0]", "[x, y, z] in body axes",
     "the antenna's point on the body"},
    {"sigma_position_m", ParameterType::nonNegative, "m", "2.0", "",
     "the standard deviation of the position readings"},
    {"sigma_velocity_m_s", ParameterType::nonNegative, "m/s", "0.1", "",
     "the standard deviation of the velocity readings"},
    {"sigma_course_rad", ParameterType::nonNegative, "rad", "0.017453292519943295", "",
     "the standard deviation of the course reading"},
    {"course_min_speed_m_s", ParameterType::nonNegative, "m/s", "2.0", "",
     "below this speed the course is withheld"},
    {"period_s", ParameterType::nonNegative, "s", "0.02", "",
     "the time between readings (0: every step)"},
    {"outages_s", ParameterType::any, "s", "[]", "an array of [t0, t1] windows, 0 ≤ t0 < t1",
     "the windows without readings"},
});

}  // namespace mbobs::sensors

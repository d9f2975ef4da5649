#pragma once
/// The velocity sensor's parameters, declared once (mbobs/parameters.hpp): its reading declares this
/// table and the plugin's descriptor describes it. docs/sensors.md explains the sensor.
#include <array>

#include "mbobs/parameters.hpp"

namespace mbobs::sensors {

inline constexpr auto kVelocityParameters = std::to_array<ParameterDeclaration>({
    {"attach", ParameterType::string, "", "", "required: a coordinate, or a body whose angle is one",
     "the coordinate whose rate is read"},
    {"sigma", ParameterType::nonNegative, "rad/s", "0.017453292519943295", "",
     "the standard deviation of the reading's noise (1 deg/s)"},
    {"period_s", ParameterType::nonNegative, "s", "0.0", "",
     "the time between readings (0: every step)"},
});

}  // namespace mbobs::sensors

#pragma once
/// The angle sensor's parameters, declared once (mbobs/parameters.hpp): its reading declares this
/// table and the plugin's descriptor describes it. docs/sensors.md explains the sensor.
#include <array>

#include "mbobs/parameters.hpp"

namespace mbobs::sensors {

inline constexpr auto kAngleParameters = std::to_array<ParameterDeclaration>({
    {"attach", ParameterType::string, "", "", "required: a body of the model",
     "the body whose absolute angle is read"},
    {"sigma", ParameterType::nonNegative, "rad", "0.017453292519943295", "",
     "the standard deviation of the reading's noise (1 deg)"},
    {"period_s", ParameterType::nonNegative, "s", "0.0", "",
     "the time between readings (0: every step)"},
});

}  // namespace mbobs::sensors

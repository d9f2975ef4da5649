#pragma once
/// The gyroscope sensor's parameters, declared once (mbobs/parameters.hpp): its reading declares this
/// table and the plugin's descriptor describes it. docs/sensors.md explains the sensor.
#include <array>

#include "mbobs/parameters.hpp"

namespace mbobs::sensors {

inline constexpr auto kGyroscopeParameters = std::to_array<ParameterDeclaration>({
    {"attach", ParameterType::string, "", "", "required: a body of the model",
     "the body whose angular velocity is read"},
    {"sigma", ParameterType::nonNegative, "rad/s", "0.0009839439", "",
     "the standard deviation of the reading's noise"},
    {"period_s", ParameterType::nonNegative, "s", "0.0", "",
     "the time between readings (0: every step)"},
});

}  // namespace mbobs::sensors

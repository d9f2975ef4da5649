#pragma once
/// The wheel-encoder sensor's parameters, declared once (mbobs/parameters.hpp): its reading declares this
/// table and the plugin's descriptor describes it. docs/sensors.md explains the sensor.
#include <array>

#include "mbobs/parameters.hpp"

namespace mbobs::sensors {

inline constexpr auto kWheelEncoderParameters = std::to_array<ParameterDeclaration>({
    {"attach", ParameterType::string, "", "", "required: a coordinate of the model",
     "the wheel's spin coordinate"},
    {"pulses_per_revolution", ParameterType::integer, "1", "48", "from 1 to the sensor's maximum",
     "the encoder's pulses per revolution"},
    {"sigma", ParameterType::nonNegative, "rad", "", "",
     "the standard deviation of the reading's noise (default: the quantum 2π/pulses over √12)"},
    {"period_s", ParameterType::nonNegative, "s", "0.01", "",
     "the time between readings (0: every step)"},
});

}  // namespace mbobs::sensors

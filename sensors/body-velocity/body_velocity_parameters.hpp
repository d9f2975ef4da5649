#pragma once
/// The body-velocity sensor's parameters, declared once (mbobs/parameters.hpp): its reading declares this
/// table and the plugin's descriptor describes it. docs/sensors.md explains the sensor.
#include <array>

#include "mbobs/parameters.hpp"

namespace mbobs::sensors {

inline constexpr auto kBodyVelocityParameters = std::to_array<ParameterDeclaration>({
    {"attach", ParameterType::string, "", "", "required: a spatial body of the model",
     "the body whose velocity is read"},
    {"channels", ParameterType::any, "", "[\"x\"]", "a name or a list of names from x, y, z",
     "the body axes read"},
    {"offset_m", ParameterType::numbers, "m", "[0.0, 0.0, 0.0]", "[x, y, z] in body axes",
     "the point whose velocity is read"},
    {"sigma_velocity_m_s", ParameterType::any, "m/s", "0.05", "a number ≥ 0, or one per channel",
     "the standard deviation of the readings' noise"},
    {"period_s", ParameterType::nonNegative, "s", "0.01", "",
     "the time between readings (0: every step)"},
});

}  // namespace mbobs::sensors

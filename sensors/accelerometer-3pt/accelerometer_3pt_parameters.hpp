#pragma once
/// The three-point accelerometer's parameters, declared once (mbobs/parameters.hpp): its reading
/// declares this table and the plugin's descriptor describes it. accelerometer_3pt.hpp explains it.
#include <array>

#include "mbobs/parameters.hpp"

namespace mbobs::sensors {

inline constexpr auto kAccelerometer3ptParameters = std::to_array<ParameterDeclaration>({
    {"attach", ParameterType::string, "", "", "required: a body of the model",
     "the body whose first-to-second point direction is the sensing axis"},
    {"sigma", ParameterType::nonNegative, "m/s^2", "0.05637583", "", "the standard deviation of the reading's noise"},
    {"period_s", ParameterType::nonNegative, "s", "0.0", "", "the time between readings (0: every step)"},
    {"point_body", ParameterType::string, "", "", "a body of the model; default the attached body",
     "the body that carries the measured point"},
    {"point", ParameterType::choice, "", "\"second\"", "first|second", "which point of point_body is measured (a moving one)"},
    {"jacobian", ParameterType::choice, "", "\"exact\"", "exact|reference",
     "the derivative of the reading, or the toolbox's I/L^2 rule"},
});

}  // namespace mbobs::sensors

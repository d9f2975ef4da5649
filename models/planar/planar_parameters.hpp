#pragma once
/// The planar model's parameters, declared once (mbobs/parameters.hpp): its factory reads against
/// this table and the plugin's descriptor describes it.
#include <array>

#include "mbobs/parameters.hpp"

namespace mbobs::models::planar {

inline constexpr auto kPlanarParameters = std::to_array<ParameterDeclaration>({
    {"mechanism", ParameterType::string, "", "", "required",
     "the path of a mechanism file (docs/mechanism-format.md), e.g. configs/mechanisms/slider-crank.json"},
});

}  // namespace mbobs::models::planar

#pragma once
/// AerrorEKF's parameters: errorEKF_FE's table and the adaptation's keys (adaptive_plant_noise.hpp),
/// declared once (mbobs/parameters.hpp).
#include "error_ekf_fe_parameters.hpp"

namespace mbobs::filters {

inline constexpr auto kAerrorEkfParameters = joined(kErrorEkfFeParameters, std::to_array<ParameterDeclaration>({
    {"adaptation_window", PT::integer, "updates", "50", "≥ 1", "updates averaged by the plant-noise estimate"},
    {"adaptation_form", PT::choice, "", "\"textbook\"", "textbook|reference",
     "the textbook covariance matching over the steps since the previous update, or the toolbox's form"},
}));

}  // namespace mbobs::filters

#pragma once
/// errorEKF_FE's parameters, declared once (mbobs/parameters.hpp): ErrorEkfFeOptions::read reads
/// against this table and the plugin's descriptor describes it. docs/filters.md explains each.
#include "noise_declarations.hpp"

namespace mbobs::filters {

inline constexpr auto kErrorEkfFeParameters = std::to_array<ParameterDeclaration>({
    {"init_var_z", PT::nonNegative, "[z]^2", "", "", "initial variance (P0) of the position errors"},
    {"init_var_zp", PT::nonNegative, "[z]^2/s^2", "", "", "initial variance (P0) of the velocity errors"},
    {"init_var_zpp", PT::nonNegative, "[z]^2/s^4", "", "", "initial variance (P0) of the acceleration errors"},
    {"transition_noise_z", PT::nonNegative, "[z]^2", "", "", "accepted, unused by this filter"},
    {"transition_noise_zp", PT::nonNegative, "[z]^2/s", "", "", "accepted, unused by this filter"},
    {"transition_noise_zpp", PT::nonNegative, "[z]^2/s^4 per step", "", "",
     "variance added to the acceleration error at every step"},
    {"formulation", PT::choice, "", "\"ali3p\"", "ali3p|matrixr", "the prediction, as errorEKF's"},
    {"correction", PT::choice, "", "\"first_order\"", "first_order|position_problem", "the correction, as errorEKF's"},
});

}  // namespace mbobs::filters

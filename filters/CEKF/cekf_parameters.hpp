#pragma once
/// CEKF's parameters, declared once (mbobs/parameters.hpp): CekfOptions::read reads against
/// this table and the plugin's descriptor describes it. docs/filters.md explains each.
#include "noise_declarations.hpp"

namespace mbobs::filters {

inline constexpr auto kCekfParameters = std::to_array<ParameterDeclaration>({
    {"init_var_z", PT::nonNegative, "[z]^2", "", "", "initial variance (P0) of the DOFs' positions"},
    {"init_var_zp", PT::nonNegative, "[z]^2/s^2", "", "", "initial variance (P0) of the DOFs' velocities"},
    {"init_var_zpp", PT::nonNegative, "[z]^2/s^4", "", "", "accepted, unused by this filter"},
    {"transition_noise_z", PT::nonNegative, "[z]^2", "", "", "accepted, unused by this filter"},
    {"transition_noise_zp", PT::nonNegative, "[z]^2/s", "", "", "continuous PSD, upper block of Qc"},
    {"transition_noise_zpp", PT::nonNegative, "[z]^2/s^3", "", "", "continuous PSD, lower block of Qc"},
    {"tolerance", PT::positive, "‖g‖₂ (mixed units)", "1e-05", "", "Newton stopping tolerance of the trapezoidal step"},
    {"max_iterations", PT::integer, "", "1000", "≥ 1", "Newton iterations per step"},
    {"riccati_substeps", PT::integer, "", "1", "≥ 1",
     "explicit-Euler substeps of the Riccati step, with F, H and Qc frozen"},
    {"f21_exact_coupling", PT::boolean, "", "false", "", "true: the full coupling term F21, column by column"},
    {"reference_innovation_sign", PT::boolean, "", "false", "",
     "true: lastInnovation() is ŷ − y, the sign of the reference's stored innovation (the estimate does not change)"},
});

}  // namespace mbobs::filters

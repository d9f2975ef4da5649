#pragma once
/// BatchMRF's parameters, declared once (mbobs/parameters.hpp): BatchMrfOptions::read reads against
/// this table and the plugin's descriptor describes it. docs/filters.md explains each.
#include "noise_declarations.hpp"

namespace mbobs::filters {

inline constexpr auto kBatchMrfParameters = std::to_array<ParameterDeclaration>({
    {"sigma_acceleration", PT::positive, "[z]/s^2", "3.4906585039886591", "", "σ of the dynamics residual (deg(200))"},
    {"sigma_position", PT::positive, "[z]", "0.0017453292519943296", "", "σ of the position integration residual (deg(0.1))"},
    {"sigma_velocity", PT::positive, "[z]/s", "0.0087266462599716477", "", "σ of the velocity integration residual (deg(0.5))"},
    {"sigma_initial_position", PT::positive, "[z]", "0.3490658503988659", "", "σ of the prior on the initial position (deg(20))"},
    {"max_iterations", PT::integer, "", "50", "≥ 1", "Gauss–Newton / Levenberg–Marquardt iterations"},
    {"tolerance", PT::positive, "‖Δx‖ / 3N", "1e-05", "", "stop below it"},
    {"initial_damping", PT::nonNegative, "1", "10000.0", "", "the first λ of the damping"},
    {"damping_factor", PT::positive, "1", "0.3", "", "λ is multiplied by it every iteration"},
    {"initial_guess", PT::choice, "", "\"DEKF\"", "DEKF|uncorrected", "the trajectory the iterations start from"},
});

}  // namespace mbobs::filters

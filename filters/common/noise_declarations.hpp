#pragma once
/// The declarations (mbobs/parameters.hpp) of the six noise keys NoiseParameters::read reads,
/// in the forms the filters use them, and their defaults per mechanism from the shipped tuning
/// table. The defaults are "" here: they depend on the model (noiseDefaultsPerModel).
/// [z] is the unit of the DOF (rad for an angle, m for a length).
#include <array>
#include <string>

#include <nlohmann/json.hpp>

#include "mbobs/parameters.hpp"

namespace mbobs::filters {

using PT = ParameterType;

/// errorEKF, DEKF, UKF: the state [z; ż] of the DOFs, per-DOF values accepted.
inline constexpr auto kDofStateNoiseDeclarations = std::to_array<ParameterDeclaration>({
    {"init_var_z", PT::perDof, "[z]^2", "", "", "initial variance (P0) of the DOFs' positions"},
    {"init_var_zp", PT::perDof, "[z]^2/s^2", "", "", "initial variance (P0) of the DOFs' velocities"},
    {"init_var_zpp", PT::nonNegative, "[z]^2/s^4", "", "", "accepted, unused by this filter"},
    {"transition_noise_z", PT::nonNegative, "[z]^2", "", "", "accepted, unused by this filter"},
    {"transition_noise_zp", PT::perDof, "[z]^2/s", "", "", "q_a of the Van Loan plant noise (velocity-noise PSD)"},
    {"transition_noise_zpp", PT::perDof, "[z]^2/s^3", "", "",
     "q_b of the Van Loan plant noise (acceleration-noise PSD)"},
});

/// SCKF, DIEKFpm: the full state [q; q̇].
inline constexpr auto kFullStateNoiseDeclarations = std::to_array<ParameterDeclaration>({
    {"init_var_z", PT::nonNegative, "[q]^2", "", "", "initial variance (P0) of every position coordinate"},
    {"init_var_zp", PT::nonNegative, "[q]^2/s^2", "", "", "initial variance (P0) of every velocity"},
    {"init_var_zpp", PT::nonNegative, "[z]^2/s^4", "", "", "accepted, unused by this filter"},
    {"transition_noise_z", PT::nonNegative, "[z]^2", "", "", "accepted, unused by this filter"},
    {"transition_noise_zp", PT::nonNegative, "[z]^2/s", "", "", "q_a of the Van Loan seed of the plant noise"},
    {"transition_noise_zpp", PT::nonNegative, "[z]^2/s^3", "", "", "q_b of the Van Loan seed of the plant noise"},
});

/// SCKF, DIEKFpm: the keys of FullStateOptions both name alike (full_state_options.hpp).
inline constexpr auto kFullStateOptionDeclarations = joined(kFullStateNoiseDeclarations, std::to_array<ParameterDeclaration>({
    {"dependent_noise", PT::choice, "", "\"diagonal\"", "diagonal|tangent",
     "the plant noise of the dependent coordinates: the reference's diagonal, or through R (for study only)"},
    {"dependent_noise_variance", PT::nonNegative, "[q]^2 and [q]^2/s^2 per step", "1.0", "",
     "the variance on the diagonal of the dependent coordinates (with diagonal)"},
    {"constraint_tolerance", PT::positive, "‖[Φ; Φq q̇]‖₂ (constraint units)", "0.001", "",
     "the constraint error below which the iterations stop"},
}));

/// The defaults of the noise keys of `filter` (Filter::name()) per tuning key of the shipped
/// table, and "*" (the class defaults) for every other model: PluginDescriptor::defaultsPerModel.
nlohmann::json noiseDefaultsPerModel(const std::string& filter);

}  // namespace mbobs::filters

#pragma once
/// The parameters every sigma-point filter shares (SigmaPointOptions, sigma_point_filter.hpp),
/// declared once (mbobs/parameters.hpp); UKF's and SSUKF's tables add their point set's keys.
/// docs/filters.md explains each.
#include "noise_declarations.hpp"

namespace mbobs::filters {

inline constexpr auto kSigmaPointParameters = joined(kDofStateNoiseDeclarations, std::to_array<ParameterDeclaration>({
    {"integrator", PT::choice, "", "\"trapezoidal\"", "trapezoidal|euler|ali3p",
     "how each sigma point is propagated: Lagrange-Baumgarte with the trapezoidal rule (the reference) or "
     "forward Euler, or one ALI3-P step"},
    {"baumgarte_epsilon", PT::nonNegative, "1", "1.0", "", "damping ratio of the Baumgarte stabilization"},
    {"baumgarte_omega", PT::nonNegative, "rad/s", "10.0", "", "natural frequency of the Baumgarte stabilization"},
    {"trapezoidal_tolerance", PT::positive, "[q] (‖Δq‖₂)", "1e-10", "",
     "fixed-point tolerance of the trapezoidal step"},
    {"trapezoidal_max_iterations", PT::integer, "", "100", "≥ 1", "fixed-point passes per trapezoidal step"},
    {"min_eigenvalue", PT::nonNegative, "units of P", "1e-12", "",
     "every eigenvalue of P must exceed it when the sigma points are drawn"},
    {"excluded_dofs", PT::names, "", "[]", "of the model's DOFs",
     "DOFs left out of the state: they follow each point's dynamics"},
    {"penalty", PT::positive, "1", "1000000000.0", "", "ALI3-P's penalty alpha (only with integrator ali3p)"},
}));

}  // namespace mbobs::filters

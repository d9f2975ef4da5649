#pragma once
/// SCKF's parameters, declared once (mbobs/parameters.hpp): FullStateOptions::read reads against
/// this table and the plugin's descriptor describes it. docs/filters.md explains each.
#include "noise_declarations.hpp"

namespace mbobs::filters {

inline constexpr auto kSckfParameters = joined(kFullStateOptionDeclarations, std::to_array<ParameterDeclaration>({
    {"max_constraint_iterations", PT::integer, "", "5", "≥ 1", "constraint-measurement iterations per step"},
    {"constraint_noise_ratio", PT::positive, "1", "0.1", "", "alpha of the constraint noise xi = alpha D P D^T"},
    {"constraint_noise_decay", PT::nonNegative, "1", "10.0", "", "beta of the decay xi <- exp(-beta) xi"},
}));

}  // namespace mbobs::filters

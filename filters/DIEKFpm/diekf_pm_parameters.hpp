#pragma once
/// DIEKFpm's parameters, declared once (mbobs/parameters.hpp): FullStateOptions::read reads
/// against this table and the plugin's descriptor describes it. docs/filters.md explains each.
#include "noise_declarations.hpp"

namespace mbobs::filters {

inline constexpr auto kDiekfPmParameters = joined(kFullStateOptionDeclarations, std::to_array<ParameterDeclaration>({
    {"max_iterations", PT::integer, "", "2000", "≥ 1", "iterations of the iterated EKF per step"},
    {"perfect_measurement_variance", PT::positive, "(constraint units)^2", "0.001", "",
     "p: the variance of the constraint rows, before the decay"},
    {"perfect_measurement_decay", PT::nonNegative, "1", "1.0", "", "d of the decay p exp(-d k) over the iterations k"},
}));

}  // namespace mbobs::filters

#pragma once
/// UKF's parameters, declared once (mbobs/parameters.hpp): UkfOptions::read reads against this
/// table and the plugin's descriptor describes it. docs/filters.md explains each.
#include "sigma_point_parameters.hpp"

namespace mbobs::filters {

inline constexpr auto kUkfParameters = joined(kSigmaPointParameters, std::to_array<ParameterDeclaration>({
    {"alpha", PT::positive, "1", "0.001", "", "spread alpha of the sigma points"},
    {"beta", PT::number, "1", "2.0", "", "beta in the weight of the central point's covariance"},
    {"kappa", PT::number, "1", "0.0", "with alpha²(L + kappa) > 0, L = 2 DOFs", "kappa of the scaled transform"},
}));

}  // namespace mbobs::filters

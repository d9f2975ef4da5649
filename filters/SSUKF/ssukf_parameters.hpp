#pragma once
/// SSUKF's parameters, declared once (mbobs/parameters.hpp): SsukfOptions::read reads against
/// this table and the plugin's descriptor describes it.
#include "sigma_point_parameters.hpp"

namespace mbobs::filters {

inline constexpr auto kSsukfParameters = joined(kSigmaPointParameters, std::to_array<ParameterDeclaration>({
    {"alpha", PT::positive, "1", "0.001", "", "scaling alpha of the spherical simplex set"},
    {"beta", PT::number, "1", "2.0", "", "beta in the weight of the central point's covariance"},
    {"central_weight", PT::nonNegative, "1", "0.0", "[0, 1)", "W0 of the unscaled set"},
    {"threads", PT::integer, "", "1", "1 to 64", "threads that step the points (the caller's included)"},
}));

}  // namespace mbobs::filters

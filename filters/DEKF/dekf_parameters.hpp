#pragma once
/// DEKF's parameters, declared once (mbobs/parameters.hpp): Dekf::initialize reads against this
/// table and the plugin's descriptor describes it. docs/filters.md explains each.
#include "noise_declarations.hpp"

namespace mbobs::filters {

inline constexpr auto kDekfParameters = kDofStateNoiseDeclarations;

}  // namespace mbobs::filters

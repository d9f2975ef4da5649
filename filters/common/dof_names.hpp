#pragma once
/// Filter parameters that name DOFs ("excluded_dofs", "heading_velocity", per-DOF noise) resolve
/// them here, so every such key refuses a wrong name with the same message.
#include <string>

#include "mbobs/model.hpp"

namespace mbobs::filters {

/// The position in model.independentIndices() of the DOF called `name`. Throws InputError
/// "<location>: 'x1' is not an independent coordinate (DOF) of model 'fourbar'; its DOFs: theta"
/// for a dependent coordinate, or "<location>: 'yaww' is not a DOF of model 'vehicle' (did you
/// mean 'yaw'?); its DOFs: x, y, ..." for an unknown name; `alsoAccepted` (e.g. "\"default\"
/// for the DOFs not named") is appended after the list.
int dofPosition(const Model& model, const std::string& name, const std::string& location,
                const std::string& alsoAccepted = "");

}  // namespace mbobs::filters

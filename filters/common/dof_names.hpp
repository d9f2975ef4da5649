#pragma once
/// Filter parameters that name DOFs ("excluded_dofs", "heading_velocity", per-DOF noise) resolve
/// them here, so every such key refuses a wrong name with the same message.
#include <string>
#include <vector>

#include "mbobs/json_reader.hpp"
#include "mbobs/model.hpp"

namespace mbobs::filters {

/// The position in model.independentIndices() of the DOF called `name`. Throws InputError
/// "<location>: 'x1' is not an independent coordinate (DOF) of model 'fourbar'; its DOFs: theta"
/// for a dependent coordinate, or "<location>: 'yaww' is not a DOF of model 'vehicle' (did you
/// mean 'yaw'?); its DOFs: x, y, ..." for an unknown name; `alsoAccepted` (e.g. "\"default\"
/// for the DOFs not named") is appended after the list.
int dofPosition(const Model& model, const std::string& name, const std::string& location,
                const std::string& alsoAccepted = "");

/// The optional array of coordinate names at `key` (empty if absent); throws InputError naming
/// the key, or its entry, for anything but an array of strings.
std::vector<std::string> dofNameList(JsonReader& reader, const std::string& key);

/// The positions in model.independentIndices() of the DOFs not named in `excluded`, in order;
/// `location` is that of the key ("<location>/<i>" names a wrong entry); throws InputError if
/// none is left.
std::vector<int> estimatedDofs(const std::string& location, const Model& model,
                               const std::vector<std::string>& excluded);

}  // namespace mbobs::filters

#pragma once
/// The JSON Schema (draft-07) of an experiment file (docs/experiment-format.md), for editors to
/// complete and check experiment files: the keys parseExperiment reads, and inside them the
/// parameters of every plugin given, from its declarations (PluginInfo::parameters). A model's,
/// sensor's or filter's parameters are checked by its plugin's schema when the entry names a
/// plugin that declares them; a plugin that declares none leaves its parameters unchecked.
/// Each plugin's parameter schema is also under "definitions" ("#/definitions/model/vehicle"),
/// for the files of parameters a model entry's "parameters_file" names.
#include <vector>

#include <nlohmann/json.hpp>

#include "mbobs/registry.hpp"

namespace mbobs::runner {

nlohmann::json experimentSchema(const std::vector<PluginInfo>& plugins);

}  // namespace mbobs::runner

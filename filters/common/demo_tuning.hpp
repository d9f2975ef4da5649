#pragma once
/// The filters' default noise parameters per mechanism, as data: a table keyed by a model's
/// tuning key (its Model::name()) and then by "default" (every filter) or a filter's name
/// (Filter::name()), each entry a set of NoiseParameters keys (a filter's entry may also hold
/// "options", defaults of its own keys that the filter reads and checks). A filter's defaults on a model
/// are the class defaults (NoiseParameters::classDefaults), overlaid by the key's "default"
/// entry, then by its own entry; a key the table does not have gives the class defaults. The
/// shipped table is configs/tuning/reference-demo.json (the values of the demo of the reference
/// toolbox, MBDS/mbde-matlab), built into the filters and validated once, at its first use. Shared filter code
/// never names a model or a filter: a new mechanism gets demo values by an entry in that file,
/// or by reporting the name of an existing entry (a generic model, one plugin for many
/// mechanisms, reports its mechanism's name, e.g. "fourbar", as Model::name()).
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "noise_parameters.hpp"

namespace mbobs::filters {

class DemoTuning {
public:
  /// Reads and validates `table` (a JSON object; "note" keys are allowed at every level). Throws
  /// InputError naming `location` and the JSON path, e.g. "<location>: /fourbar/CEKF/init_var_z:
  /// expected a non-negative number, got -1", for anything but non-negative numbers under the
  /// NoiseParameters keys.
  DemoTuning(const nlohmann::json& table, const std::string& location);
  /// The shipped table (configs/tuning/reference-demo.json), parsed on first use.
  static const DemoTuning& shipped();

  /// The defaults of `filter` on a model with tuning key `key`.
  NoiseParameters defaultsFor(const std::string& filter, const std::string& key) const;
  /// A filter's own option defaults on a mechanism (an entry's "options" object, e.g.
  /// errorEKF_shaping's noise-state variances): the values (an empty object if none) and where
  /// they are, for the filter's reader to check them as it checks its parameters.
  struct Options {
    nlohmann::json values;
    std::string location;
  };
  Options optionsFor(const std::string& filter, const std::string& key) const;
  /// The tuning keys of the table, sorted.
  std::vector<std::string> keys() const;

private:
  struct Entry {
    NoiseParameters common;                          // class defaults + "default"
    std::map<std::string, NoiseParameters> filters;  // common + the filter's entry
    std::map<std::string, Options> options;          // a filter entry's "options"
  };
  std::map<std::string, Entry> entries_;
};

}  // namespace mbobs::filters

#pragma once
/// Creating a study's objects through mbobs::PluginRegistry, by name only: the exact model,
/// the filter's model with its errors, the sensor sets on either, κ per channel, the filter
/// and its parameters. Every error names the experiment file and the JSON path of the entry
/// that caused it: an unknown plugin (nearest name suggested), parameters a plugin refused, a
/// body the model does not have.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "mbobs/filter.hpp"
#include "mbobs/model.hpp"
#include "mbobs/plugin.hpp"
#include "mbobs/runner/experiment.hpp"
#include "mbobs/sensor_set.hpp"

namespace mbobs::runner {

class StudyFactory {
public:
  /// `referenceTuning`: ignore every filter's "overrides" (the reference's own tuning).
  StudyFactory(const Experiment& experiment, bool referenceTuning);

  const Experiment& experiment() const { return experiment_; }
  bool referenceTuning() const { return referenceTuning_; }

  /// The true model: "parameters" with "truth_parameters" merged over them.
  std::unique_ptr<Model> truthModel() const;
  /// The filter's model of model-error entry `modelError`: built from "parameters" (without
  /// "truth_parameters"), or from filter `filter`'s own "model" if it has one, then the entry's
  /// errors applied.
  std::unique_ptr<Model> filterModel(int modelError, int filter = -1) const;
  /// Which model filter `filter` runs on: 0 the experiment's, 1 + filter for its own "model".
  int modelSlot(int filter) const;
  /// The model plugin filter `filter` runs on.
  const std::string& modelPlugin(int filter) const;

  /// Which side of a run a sensor serves: the truth side synthesizes the readings (its entry's
  /// "truth_parameters" merged over its parameters), the filter side is what the filter knows.
  enum class Side { truth, filter };
  /// The sensors of sensor set `set`, attached to `model`.
  SensorSet sensors(const Model& model, int set, Side side) const;
  /// The χ² gate of every channel of `sensors` (built from set `set`): the entry's gate_chi2,
  /// 0 = no gate.
  Eigen::VectorXd gateChi2(const SensorSet& sensors, int set) const;
  /// The log column of every channel of `sensors` (built from set `set`): the entry's
  /// "log_columns", or "<label>/<k>". InputError if "log_columns" has the wrong length.
  std::vector<std::string> logColumns(const SensorSet& sensors, int set) const;
  /// makeFilterSetup with κ, the gates and the filter's parameters of (filter, set).
  FilterSetup filterSetup(const Model& filterModel, const SensorSet& filterSensors, int filter, int set) const;
  /// κ for every channel of `sensors` (built from set `set`): the sensor entries' std_scale,
  /// and with `filter` ≥ 0 its override's std_scale on the set in their place (unless
  /// --reference-tuning). InputError where a κ has neither 1 value nor one per channel.
  Eigen::VectorXd stdScale(const SensorSet& sensors, int set, int filter = -1) const;
  /// The filter's parameters on sensor set `set`: its own, with the override's keys replacing
  /// them unless referenceTuning.
  nlohmann::json filterParameters(int filter, int set) const;
  /// Whether an override applies to (filter, set).
  bool tuned(int filter, int set) const;
  std::unique_ptr<Filter> filter(int filter) const;

  /// Throws InputError unless a plugin of that kind and name exists (nearest name suggested).
  void requirePlugin(PluginKind kind, const std::string& name, const std::string& path) const;

private:
  const Experiment& experiment_;
  bool referenceTuning_;
};

/// What validateObjects found, for `mbobs validate` and the manifest.
struct ValidationSummary {
  std::size_t runs = 0;
  /// The parameters each filter resolved to (after the plugin's defaults), per sensor set
  /// and model error: {"filter": ..., "sensor_set": ..., "model_error": ..., "tuned": bool,
  /// "parameters": {...}}.
  nlohmann::json resolvedFilters = nlohmann::json::array();
  /// Every plugin used: {"kind", "name", "version", "file"}.
  nlohmann::json plugins = nlohmann::json::array();
};

/// Checks everything short of running: every plugin exists, the model and every model-error
/// copy build, every sensor attaches to both, κ fits the channels, every filter initializes
/// with its parameters on every (model error, sensor set) it runs on. Creates the objects, never
/// simulates. Throws InputError (file + JSON path) or PluginError (a plugin that throws).
ValidationSummary validateObjects(const Experiment& experiment, bool referenceTuning);

}  // namespace mbobs::runner

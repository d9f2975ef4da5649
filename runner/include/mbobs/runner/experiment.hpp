#pragma once
/// An experiment: one comparison study read from a JSON file (docs/experiment-format.md),
/// parsed and checked as far as can be done without plugins. Every error is an InputError
/// shaped "FILE: /json/path: expected ..., got ..." (unknown keys name the nearest valid key).
/// What needs the plugins (names, bodies, parameters) is checked by validateObjects()
/// (instantiate.hpp).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "mbobs/model_errors.hpp"

namespace mbobs::runner {

/// The most timing repetitions of a run (the experiment's "timing_repetitions", `mbobs
/// estimate --timing-repetitions`): each repeats the whole run.
inline constexpr int kMaxTimingRepetitions = 1000;
/// The most runs in a study's grid (model errors × sensor sets × filters × repetitions).
inline constexpr std::uint64_t kMaxGridRuns = 10000000;

/// One sensor of a sensor set. `parameters` is what the sensor plugin gets: every key of the
/// entry except those mbobs reads itself ("plugin", "std_scale", "truth_parameters", "label",
/// "log_columns", "gate_chi2"), so "attach", "sigma", "period_s" and the plugin's own.
struct SensorEntry {
  std::string plugin;
  nlohmann::json parameters = nlohmann::json::object();
  /// Merged over `parameters` (RFC 7386 merge patch) for the truth-side sensor only: what the
  /// real device does that the filter's sensor model does not know (a bias, another σ). Null:
  /// the truth-side sensor is the filter's.
  nlohmann::json truthParameters;
  /// The name of the sensor in recorded logs (columns "<label>/<k>"): the entry's "label", or
  /// "<plugin>:<attach>", or "<plugin><index in the set>" where that is not unique in the set.
  std::string label;
  bool labelGiven = false;
  /// The log column of each channel, when given ("log_columns"; "" for a null entry: a channel
  /// the log does not record, never read); empty vector: "<label>/<k>".
  std::vector<std::string> logColumns;
  /// χ² threshold (1 degree of freedom) of the per-channel Mahalanobis gate; 0 = no gate.
  double gateChi2 = 0.0;
  /// κ: the filter assumes κ·σ. Empty = 1 for every channel; one value = every channel;
  /// otherwise one value per channel of the sensor.
  std::vector<double> stdScale;
  std::string path;  ///< JSON path of the entry, e.g. "/sensor_sets/0/sensors/1"

  /// The truth-side sensor's parameters: `parameters` merged with `truthParameters`.
  nlohmann::json truthSideParameters() const;
};

struct SensorSetEntry {
  std::string name;
  std::string note;
  std::vector<SensorEntry> sensors;
  std::string path;
};

/// Filter parameters that replace (key by key) the filter's own on some sensor sets: a tuning
/// that works where the reference tuning does not. `mbobs run --reference-tuning` ignores them.
struct TuningOverride {
  std::vector<std::string> sensorSets;
  nlohmann::json parameters = nlohmann::json::object();
  /// κ per sensor label ("std_scale": one value, or one per channel) for this filter on these
  /// sets, in place of the sensor entry's own std_scale (which the other filters keep).
  std::map<std::string, std::vector<double>> stdScale;
  std::string note;
  std::string path;

  /// "std_scale" as the experiment writes it: {"<label>": κ or [κ per channel], ...}.
  nlohmann::json stdScaleJson() const;
};

/// A κ as the experiment writes it: one number, or an array of one per channel.
nlohmann::json stdScaleToJson(const std::vector<double>& scale);

struct FilterEntry {
  std::string name;    ///< label in the tables (unique), default the plugin name
  std::string plugin;
  /// The filter's own model ("model": {"plugin", "parameters"}), e.g. a single-track baseline
  /// beside the experiment's multibody car on the same log; empty plugin: the experiment's model.
  /// Only with a "log" that scores the runs by model outputs (its DOFs differ from the truth's).
  std::string modelPlugin;
  nlohmann::json modelParameters = nlohmann::json::object();
  nlohmann::json parameters = nlohmann::json::object();  ///< only what the user wrote
  std::vector<std::string> sensorSets;  ///< the sets it runs on; empty = every set
  std::vector<TuningOverride> overrides;
  std::string note;
  std::string path;

  bool runsOn(const std::string& sensorSet) const;
  /// The override for a sensor set, or nullptr.
  const TuningOverride* overrideFor(const std::string& sensorSet) const;
};

struct ModelErrorEntry {
  std::string name;  ///< label (unique), default the kinds joined by '+' (and the scale)
  ModelErrors errors;
  std::string path;
};

struct OutputOptions {
  bool plots = true;        ///< PNG plots with gnuplot (per run of repetition 0, and per study)
  bool historyCsv = false;  ///< runs/<run>.csv: truth, estimate, uncorrected, σ per step
};

/// A recorded log that replaces the simulated ground truth and the synthesized readings
/// (docs/vehicle-log-format.md).
struct LogSource {
  bool enabled = false;
  std::string file;    ///< absolute path (a relative "file" is taken from the experiment's folder)
  bool truth = false;  ///< the log's "true/..." columns score the run
  std::string timeColumn = "t_s";  ///< the log's time column ("time_column")
  /// The log's clock at the experiment's t = 0 ("time_origin_s"): a row at log time τ is the
  /// instant τ − origin of the run.
  double timeOrigin = 0.0;
  /// Model output → the log column that holds its measured truth ("output_truth"); an empty
  /// cell: no truth at that instant. Outputs are scored over the instants that have one.
  std::vector<std::pair<std::string, std::string>> outputTruth;
  /// "repeated_readings": "drop": a channel reading equal to the same column's previous row is
  /// no reading (a logger that holds a sampled channel between its updates); "keep" (default).
  bool dropRepeatedReadings = false;
  std::string path = "/log";
};

struct Experiment {
  std::string file;  ///< where it was read from (prefix of every message)
  /// The absolute folder of the experiment file: what "${experiment_dir}" stands for in the
  /// string values of the model, sensor and filter parameters.
  std::string directory;
  std::string name;
  std::string note;
  std::string modelPlugin;
  nlohmann::json modelParameters = nlohmann::json::object();
  /// Merged over modelParameters (RFC 7386 merge patch) for the TRUE model only; null: none.
  nlohmann::json modelTruthParameters;
  LogSource log;
  std::vector<ModelErrorEntry> modelErrors;  ///< at least one
  std::vector<SensorSetEntry> sensorSets;    ///< at least one
  std::vector<FilterEntry> filters;          ///< at least one
  double dt = 0.0;        ///< s
  double duration = 0.0;  ///< s
  int repetitions = 1;    ///< Monte Carlo repetitions (noise realisations)
  std::uint64_t seed = 10;
  int timingRepetitions = 5;
  /// Integrator of the truth and uncorrected-model simulations ("truth_formulation"):
  /// "matrixr" (the reference protocol) or a name of makeFormulation ("ali3p": ALI3-P started
  /// from the initial accelerations, for stiff models such as the vehicle).
  std::string truthFormulation = "matrixr";
  OutputOptions output;

  /// The parameters of the true model: modelParameters merged with modelTruthParameters.
  nlohmann::json truthModelParameters() const;
  /// Filter steps of every run: ceil(duration/dt) as the simulation takes them.
  Eigen::Index steps() const;
  int sensorSetIndex(const std::string& name) const;  ///< −1 if none
  /// The resolved experiment (defaults filled in): a valid experiment file itself.
  nlohmann::json toJson() const;
};

/// Parses and checks an experiment document; `file` prefixes the messages.
Experiment parseExperiment(const nlohmann::json& document, const std::string& file);

/// Reads a JSON file strictly (mbobs/json_text.hpp: syntax errors with line and column, a key
/// given twice in an object with its JSON path, nesting depth, numbers beyond a double) and
/// parses it as an experiment.
Experiment readExperimentFile(const std::string& path);

}  // namespace mbobs::runner

#include "mbobs/runner/experiment.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "json_path.hpp"
#include "json_values.hpp"
#include "mbobs/error.hpp"
#include "mbobs/json_reader.hpp"
#include "mbobs/json_text.hpp"

namespace mbobs::runner {
namespace {

using nlohmann::json;

constexpr double kMaxSteps = 1e7;
constexpr int kMaxRepetitions = 1000000;

/// Names of sensor sets, each one known (nearest suggested otherwise), none twice.
std::vector<std::string> readSetNames(const json& value, const Where& where,
                                      const std::vector<std::string>& known) {
  requireArray(value, where, "a non-empty array of sensor-set names", true);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const Where at = where.child(i);
    const std::string name = readString(value[i], at);
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      const std::string nearest = JsonReader::nearest(name, known);
      at.fail("expected the name of a sensor set (" + list + "), got \"" + name + "\"" +
              (nearest.empty() ? "" : "; did you mean '" + nearest + "'?"));
    }
    if (std::find(out.begin(), out.end(), name) != out.end())
      at.fail("sensor set \"" + name + "\" listed twice");
    out.push_back(name);
  }
  return out;
}

ModelErrorEntry readModelError(const json& value, const Where& where) {
  requireObject(value, where, "an object {\"kinds\": [...], \"scale\": ...}");
  checkKeys(value, where, {"name", "kinds", "scale", "note"});
  ModelErrorEntry entry;
  entry.path = where.path;
  const json& kinds = require(value, where, "kinds", "an array of model-error names");
  const Where kindsAt = where.child("kinds");
  requireArray(kinds, kindsAt, "an array of model-error names ([] for none)", false);
  const auto names = ModelErrors::names();
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    const Where at = kindsAt.child(i);
    const std::string name = readString(kinds[i], at);
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      const std::string nearest = JsonReader::nearest(name, names);
      at.fail("expected a model error (" + list + "), got \"" + name + "\"" +
              (nearest.empty() ? "" : "; did you mean '" + nearest + "'?"));
    }
    const auto kind = ModelErrors::parse(name);
    if (entry.errors.has(kind)) at.fail("model error \"" + name + "\" listed twice");
    entry.errors.kinds.push_back(kind);
  }
  if (const json* scale = find(value, "scale"))
    entry.errors.scale = readNumber(*scale, where.child("scale"), "a finite number");
  std::string fallback;
  for (const auto kind : entry.errors.kinds) {
    if (!fallback.empty()) fallback += '+';
    fallback += ModelErrors::name(kind);
  }
  if (fallback.empty()) fallback = "none";
  if (entry.errors.scale != 1.0 && !entry.errors.kinds.empty()) {
    std::ostringstream s;
    s << fallback << " x" << entry.errors.scale;
    fallback = s.str();
  }
  if (find(value, "name") != nullptr) entry.name = readString(value["name"], where.child("name"));
  else entry.name = fallback;
  return entry;
}

std::vector<double> readStdScale(const json& value, const Where& where) {
  const std::string expected = "a positive number or an array of positive numbers (one per channel)";
  std::vector<double> out;
  if (value.is_array()) {
    if (value.empty()) where.fail("expected " + expected + ", got an empty array");
    for (std::size_t i = 0; i < value.size(); ++i) {
      const double x = readNumber(value[i], where.child(i), "a positive number");
      if (!(x > 0.0)) where.child(i).fail("expected a positive number, got " + describe(value[i]));
      out.push_back(x);
    }
    return out;
  }
  const double x = readNumber(value, where, expected);
  if (!(x > 0.0)) where.fail("expected " + expected + ", got " + describe(value));
  out.push_back(x);
  return out;
}

/// A name that can be a CSV column of a log: non-empty, no ',', no quote, no line break.
void checkColumnName(const std::string& name, const Where& where, const std::string& what) {
  if (name.find_first_of(",\"\r\n") != std::string::npos)
    where.fail("expected " + what + " without ',', '\"' or line breaks (it names CSV columns), got \"" + name + "\"");
}

SensorEntry readSensor(const json& value, const Where& where, double dt) {
  requireObject(value, where,
                "a sensor object {\"plugin\": ..., \"attach\": ..., \"sigma\": ..., ...}");
  SensorEntry entry;
  entry.path = where.path;
  entry.plugin = readString(require(value, where, "plugin", "the sensor plugin's name, e.g. \"gyroscope\""),
                            where.child("plugin"));
  // The default label "<plugin>:<attach>" names CSV columns: a name that cannot be one is refused
  // here, where the user wrote it (not later, in the resolved experiment).
  checkColumnName(entry.plugin, where.child("plugin"), "a plugin name");
  const std::string attach =
      readString(require(value, where, "attach", "the name of a body or coordinate of the model"), where.child("attach"));
  if (!find(value, "label"))
    checkColumnName(attach, where.child("attach"), "an attachment name (or give the sensor a \"label\")");
  if (const json* sigma = find(value, "sigma")) {
    const double s = readNumber(*sigma, where.child("sigma"), "a non-negative number");
    if (!(s >= 0.0)) where.child("sigma").fail("expected a non-negative number, got " + describe(*sigma));
  }
  if (const json* period = find(value, "period_s")) {
    const Where at = where.child("period_s");
    const double p = readNumber(*period, at, "a non-negative number of seconds");
    if (!(p >= 0.0)) at.fail("expected a non-negative number of seconds, got " + describe(*period));
    if (p > 0.0) {
      const double ratio = p / dt;
      const double k = std::round(ratio);
      if (k < 1.0 || std::abs(ratio - k) > 1e-9 * std::max(1.0, ratio))
        at.fail("expected a multiple of dt = " + json(dt).dump() +
                " s (or 0 for every step), got " + describe(*period));
    }
  }
  if (const json* scale = find(value, "std_scale")) entry.stdScale = readStdScale(*scale, where.child("std_scale"));
  if (const json* truth = find(value, "truth_parameters"))
    entry.truthParameters = requireObject(*truth, where.child("truth_parameters"),
                                          "an object of sensor parameters for the truth-side sensor");
  if (const json* label = find(value, "label")) {
    entry.label = readString(*label, where.child("label"));
    checkColumnName(entry.label, where.child("label"), "a sensor label");
    entry.labelGiven = true;
  }
  if (const json* columns = find(value, "log_columns")) {
    const Where at = where.child("log_columns");
    requireArray(*columns, at, "an array of log column names, one per channel", true);
    for (std::size_t i = 0; i < columns->size(); ++i) {
      if ((*columns)[i].is_null()) {  // never read: a channel the log does not record
        entry.logColumns.emplace_back();
        continue;
      }
      entry.logColumns.push_back(readString((*columns)[i], at.child(i)));
      checkColumnName(entry.logColumns.back(), at.child(i), "a log column name");
    }
    if (std::all_of(entry.logColumns.begin(), entry.logColumns.end(), [](const auto& c) { return c.empty(); }))
      at.fail("expected at least one column name (every channel null: the sensor would never read)");
  }
  if (const json* gate = find(value, "gate_chi2")) {
    const Where at = where.child("gate_chi2");
    entry.gateChi2 = readNumber(*gate, at, "a positive number (chi-square threshold per channel, 1 degree of freedom)");
    if (!(entry.gateChi2 > 0.0))
      at.fail("expected a positive number (chi-square threshold per channel, 1 degree of freedom; "
              "leave it out for no gate), got " + describe(*gate));
  }
  static const std::set<std::string> ownKeys{"plugin", "std_scale", "truth_parameters", "label", "log_columns",
                                             "gate_chi2"};
  for (const auto& item : value.items())
    if (!ownKeys.count(item.key())) entry.parameters[item.key()] = item.value();
  return entry;
}

/// Default labels "<plugin>:<attach>"; where two entries of the set would share one (or an
/// explicit label), "<plugin><index>". Labels and log columns must be unique in the set.
void assignLabels(SensorSetEntry& set, const Where& where) {
  std::map<std::string, int> defaults;
  for (const auto& s : set.sensors)
    if (!s.labelGiven) ++defaults[s.plugin + ":" + s.parameters.value("attach", std::string())];
  for (const auto& s : set.sensors)
    if (s.labelGiven) ++defaults[s.label];
  for (std::size_t i = 0; i < set.sensors.size(); ++i) {
    auto& s = set.sensors[i];
    if (s.labelGiven) continue;
    const std::string plain = s.plugin + ":" + s.parameters.value("attach", std::string());
    s.label = defaults[plain] == 1 ? plain : s.plugin + std::to_string(i);
  }
  std::set<std::string> labels, columns;
  for (std::size_t i = 0; i < set.sensors.size(); ++i) {
    const auto& s = set.sensors[i];
    if (!labels.insert(s.label).second)
      where.child("sensors").child(i).child("label").fail("expected a label no other sensor of the set has, got \"" +
                                                           s.label + "\"");
    for (std::size_t k = 0; k < s.logColumns.size(); ++k)
      if (!s.logColumns[k].empty() && !columns.insert(s.logColumns[k]).second)
        where.child("sensors").child(i).child("log_columns").child(k).fail(
            "expected a column name no other channel of the set has, got \"" + s.logColumns[k] + "\"");
  }
}

/// Replaces every "${experiment_dir}" in the string values of `value` (recursively).
void substituteDirectory(json& value, const std::string& directory) {
  static const std::string token = "${experiment_dir}";
  if (value.is_string()) {
    std::string text = value.get<std::string>();
    for (std::size_t at = text.find(token); at != std::string::npos; at = text.find(token, at + directory.size()))
      text.replace(at, token.size(), directory);
    value = text;
  } else if (value.is_structured()) {
    for (auto& item : value) substituteDirectory(item, directory);
  }
}

SensorSetEntry readSensorSet(const json& value, const Where& where, double dt) {
  requireObject(value, where, "a sensor set {\"name\": ..., \"sensors\": [...]}");
  checkKeys(value, where, {"name", "sensors", "note"});
  SensorSetEntry entry;
  entry.path = where.path;
  entry.name = readString(require(value, where, "name", "a name for the tables"), where.child("name"));
  entry.note = optionalString(value, where, "note");
  const Where sensorsAt = where.child("sensors");
  const json& sensors = require(value, where, "sensors", "a non-empty array of sensors");
  requireArray(sensors, sensorsAt, "a non-empty array of sensors", true);
  for (std::size_t i = 0; i < sensors.size(); ++i)
    entry.sensors.push_back(readSensor(sensors[i], sensorsAt.child(i), dt));
  assignLabels(entry, where);
  return entry;
}

/// `top` over `base` key by key, objects recursively; unlike an RFC 7386 merge patch a null in
/// `top` is kept as a value (a plugin parameter may be null: a log column mapped to none).
void overlay(json& base, const json& top) {
  for (const auto& item : top.items()) {
    auto it = base.find(item.key());
    if (it != base.end() && it->is_object() && item.value().is_object()) overlay(*it, item.value());
    else base[item.key()] = item.value();
  }
}

/// A model entry's parameters: its "parameters_file" (a JSON object of the plugin's parameters,
/// read strictly; relative to the experiment's folder, "${experiment_dir}" allowed) with its
/// "parameters" laid over it (overlay), so an experiment names a car and changes a few keys.
json readModelParameters(const json& model, const Where& at, const std::string& directory) {
  json parameters = json::object();
  if (const json* file = find(model, "parameters_file")) {
    json name = readString(*file, at.child("parameters_file"));
    substituteDirectory(name, directory);
    std::filesystem::path path(name.get<std::string>());
    if (path.is_relative()) path = std::filesystem::path(directory) / path;
    try {
      parameters = readStrictJsonFile(path.lexically_normal().string());
    } catch (const InputError& e) {
      at.child("parameters_file").fail(e.what());
    }
    if (!parameters.is_object())
      at.child("parameters_file").fail("expected a file holding a JSON object of model parameters, got " +
                                       describe(parameters) + " in " + path.lexically_normal().string());
  }
  if (const json* given = find(model, "parameters"))
    overlay(parameters, requireObject(*given, at.child("parameters"), "an object of model parameters"));
  return parameters;
}

FilterEntry readFilter(const json& value, const Where& where, const std::vector<std::string>& sets,
                       const std::string& directory) {
  requireObject(value, where, "a filter {\"plugin\": ..., \"parameters\": {...}}");
  checkKeys(value, where, {"name", "plugin", "parameters", "sensor_sets", "overrides", "model", "note"});
  FilterEntry entry;
  entry.path = where.path;
  entry.plugin = readString(require(value, where, "plugin", "the filter plugin's name, e.g. \"UKF\""),
                            where.child("plugin"));
  if (const json* model = find(value, "model")) {
    const Where at = where.child("model");
    requireObject(*model, at, "the filter's own model {\"plugin\": ..., \"parameters\": {...}}");
    checkKeys(*model, at, {"plugin", "parameters", "parameters_file"});
    entry.modelPlugin = readString(require(*model, at, "plugin", "the model plugin's name"), at.child("plugin"));
    entry.modelParameters = readModelParameters(*model, at, directory);
  }
  entry.name = find(value, "name") ? readString(value["name"], where.child("name")) : entry.plugin;
  entry.note = optionalString(value, where, "note");
  if (const json* parameters = find(value, "parameters"))
    entry.parameters = requireObject(*parameters, where.child("parameters"),
                                     "an object of filter parameters");
  if (const json* only = find(value, "sensor_sets"))
    entry.sensorSets = readSetNames(*only, where.child("sensor_sets"), sets);
  if (const json* overrides = find(value, "overrides")) {
    const Where at = where.child("overrides");
    requireArray(*overrides, at, "an array of overrides", false);
    std::set<std::string> covered;
    for (std::size_t i = 0; i < overrides->size(); ++i) {
      const Where o = at.child(i);
      const json& item = (*overrides)[i];
      requireObject(item, o, "an override {\"sensor_sets\": [...], \"parameters\": {...}, \"note\": ...}");
      checkKeys(item, o, {"sensor_sets", "parameters", "std_scale", "note"});
      TuningOverride override;
      override.path = o.path;
      override.sensorSets = readSetNames(require(item, o, "sensor_sets", "an array of sensor-set names"),
                                         o.child("sensor_sets"), sets);
      for (std::size_t k = 0; k < override.sensorSets.size(); ++k) {
        const auto& name = override.sensorSets[k];
        if (!covered.insert(name).second)
          o.child("sensor_sets").child(k).fail("sensor set \"" + name +
                                               "\" already has an override in this filter");
        if (!entry.runsOn(name))
          o.child("sensor_sets").child(k).fail("the filter does not run on sensor set \"" + name +
                                               "\" (see its \"sensor_sets\")");
      }
      if (const json* scales = find(item, "std_scale")) {
        const Where scaleAt = o.child("std_scale");
        requireObject(*scales, scaleAt, "an object {\"<sensor label>\": κ, ...}");
        for (const auto& scale : scales->items())
          override.stdScale[scale.key()] = readStdScale(scale.value(), scaleAt.child(scale.key()));
      }
      if (override.stdScale.empty() || find(item, "parameters") != nullptr)
        override.parameters = requireObject(require(item, o, "parameters", "an object of filter parameters, or a \"std_scale\""),
                                            o.child("parameters"), "an object of filter parameters");
      override.note = optionalString(item, o, "note");
      entry.overrides.push_back(std::move(override));
    }
  }
  return entry;
}

/// The log's clock and what it scores besides the DOFs: "time_column", "time_origin_s",
/// "output_truth" and "repeated_readings".
void readLogClock(const json& log, const Where& at, LogSource& out) {
  if (const json* column = find(log, "time_column")) {
    out.timeColumn = readString(*column, at.child("time_column"));
    checkColumnName(out.timeColumn, at.child("time_column"), "a log column name");
  }
  if (const json* origin = find(log, "time_origin_s"))
    out.timeOrigin = readNumber(*origin, at.child("time_origin_s"), "a finite number of seconds");
  if (const json* truth = find(log, "output_truth")) {
    const Where truthAt = at.child("output_truth");
    requireObject(*truth, truthAt, "an object {\"<model output>\": \"<log column>\", ...}");
    for (const auto& item : truth->items()) {
      const std::string column = readString(item.value(), truthAt.child(item.key()));
      checkColumnName(column, truthAt.child(item.key()), "a log column name");
      out.outputTruth.emplace_back(item.key(), column);
    }
  }
  const std::string repeated = optionalString(log, at, "repeated_readings", "keep");
  if (repeated != "keep" && repeated != "drop")
    at.child("repeated_readings").fail("expected \"keep\" or \"drop\", got \"" + repeated + "\"");
  out.dropRepeatedReadings = repeated == "drop";
}

}  // namespace

bool FilterEntry::runsOn(const std::string& sensorSet) const {
  return sensorSets.empty() ||
         std::find(sensorSets.begin(), sensorSets.end(), sensorSet) != sensorSets.end();
}

const TuningOverride* FilterEntry::overrideFor(const std::string& sensorSet) const {
  for (const auto& o : overrides)
    if (std::find(o.sensorSets.begin(), o.sensorSets.end(), sensorSet) != o.sensorSets.end()) return &o;
  return nullptr;
}

json stdScaleToJson(const std::vector<double>& scale) { return scale.size() == 1 ? json(scale[0]) : json(scale); }

json TuningOverride::stdScaleJson() const {
  json out = json::object();
  for (const auto& [label, scale] : stdScale) out[label] = stdScaleToJson(scale);
  return out;
}

json SensorEntry::truthSideParameters() const {
  json out = parameters;
  if (truthParameters.is_object()) out.merge_patch(truthParameters);
  return out;
}

json Experiment::truthModelParameters() const {
  json out = modelParameters;
  if (modelTruthParameters.is_object()) out.merge_patch(modelTruthParameters);
  return out;
}

Eigen::Index Experiment::steps() const {
  return static_cast<Eigen::Index>(std::ceil(duration / dt - 1e-9));
}

int Experiment::sensorSetIndex(const std::string& setName) const {
  for (std::size_t i = 0; i < sensorSets.size(); ++i)
    if (sensorSets[i].name == setName) return static_cast<int>(i);
  return -1;
}

namespace {

/// The grid (model errors × the sensor sets each filter runs on × repetitions) at most
/// kMaxGridRuns runs: each is a RunSpec and a result held in memory, indexed by an int.
void checkGridSize(const Experiment& e, const Where& root) {
  // Counted with a stop as soon as it is too many (the counts multiply beyond 64 bits).
  const std::uint64_t perCell = e.modelErrors.size() * static_cast<std::uint64_t>(e.repetitions);
  const std::uint64_t maxCells = kMaxGridRuns / perCell;
  std::uint64_t cells = 0;  // (sensor set, filter) pairs that run
  for (std::size_t f = 0; f < e.filters.size() && cells <= maxCells; ++f)
    for (std::size_t s = 0; s < e.sensorSets.size() && cells <= maxCells; ++s)
      cells += e.filters[f].runsOn(e.sensorSets[s].name) ? 1 : 0;
  if (cells > maxCells)
    root.child("repetitions").fail("expected a grid of at most " + std::to_string(kMaxGridRuns) +
                                   " runs (model errors x sensor sets x filters x repetitions), got more");
}

/// "model": the plugin, its parameters (and the true model's), and the experiment's folder.
void readModelSection(const json& document, const Where& root, Experiment& e) {
  const Where modelAt = root.child("model");
  const json& model = require(document, root, "model", "{\"plugin\": ..., \"parameters\": {...}}");
  requireObject(model, modelAt, "{\"plugin\": ..., \"parameters\": {...}}");
  checkKeys(model, modelAt, {"plugin", "parameters", "parameters_file", "truth_parameters"});
  e.modelPlugin = readString(require(model, modelAt, "plugin", "the model plugin's name, e.g. \"fourbar\""),
                             modelAt.child("plugin"));
  {
    std::error_code ec;
    std::filesystem::path absolute = std::filesystem::absolute(std::filesystem::path(e.file), ec);
    if (ec) absolute = std::filesystem::path(e.file);
    e.directory = absolute.lexically_normal().parent_path().string();
  }
  e.modelParameters = readModelParameters(model, modelAt, e.directory);
  if (const json* truth = find(model, "truth_parameters"))
    e.modelTruthParameters = requireObject(*truth, modelAt.child("truth_parameters"),
                                           "an object of model parameters for the true model");
}

/// "dt", "duration", "repetitions", "timing_repetitions", "truth_formulation" and "seed".
void readSteps(const json& document, const Where& root, Experiment& e) {
  const Where dtAt = root.child("dt");
  const json& dt = require(document, root, "dt", "the filter step in seconds");
  e.dt = readNumber(dt, dtAt, "a positive number of seconds");
  if (!(e.dt > 0.0)) dtAt.fail("expected a positive number of seconds, got " + describe(dt));
  const Where durationAt = root.child("duration");
  const json& duration = require(document, root, "duration", "the simulated time in seconds");
  e.duration = readNumber(duration, durationAt, "a positive number of seconds");
  if (!(e.duration > 0.0)) durationAt.fail("expected a positive number of seconds, got " + describe(duration));
  if (e.duration < e.dt * (1.0 - 1e-9))
    durationAt.fail("expected at least dt = " + dt.dump() + " s (one filter step), got " + describe(duration));
  if (e.duration / e.dt > kMaxSteps)
    durationAt.fail("expected at most 1e7 steps of dt, got " + describe(duration) + " / " + dt.dump());

  if (const json* reps = find(document, "repetitions"))
    e.repetitions = static_cast<int>(readInteger(*reps, root.child("repetitions"), 1, kMaxRepetitions,
                                                 "an integer from 1 to 1000000"));
  if (const json* timing = find(document, "timing_repetitions"))
    e.timingRepetitions = static_cast<int>(readInteger(*timing, root.child("timing_repetitions"), 1,
                                                       kMaxTimingRepetitions, "an integer from 1 to " + std::to_string(kMaxTimingRepetitions)));
  if (const json* formulation = find(document, "truth_formulation")) {
    const std::string name = readString(*formulation, root.child("truth_formulation"));
    static const std::vector<std::string> known = {"matrixr", "matrixr-euler", "lagrange-baumgarte",
                                                   "ali3p", "ali3p-dense", "ali3p-sparse"};
    if (std::find(known.begin(), known.end(), name) == known.end())
      root.child("truth_formulation").fail("expected one of matrixr, matrixr-euler, lagrange-baumgarte, ali3p, "
                                           "ali3p-dense, ali3p-sparse, got \"" + name + "\"");
    e.truthFormulation = name;
  }
  if (const json* seed = find(document, "seed")) {
    e.seed = readSeed(*seed, root.child("seed"));
  }
}

/// "model_errors": one entry or an array of them, named apart; the toolbox demo's by default.
void readModelErrors(const json& document, const Where& root, Experiment& e) {
  if (const json* errors = find(document, "model_errors")) {
    const Where at = root.child("model_errors");
    if (errors->is_array()) {
      requireArray(*errors, at, "a model-error object or a non-empty array of them", true);
      for (std::size_t i = 0; i < errors->size(); ++i) e.modelErrors.push_back(readModelError((*errors)[i], at.child(i)));
    } else {
      e.modelErrors.push_back(readModelError(*errors, at));
    }
    std::set<std::string> names;
    for (const auto& m : e.modelErrors)
      if (!names.insert(m.name).second)
        Where{root.file, m.path}.fail("two model-error entries are called \"" + m.name +
                                      "\"; give them different \"name\"s");
  } else {
    ModelErrorEntry demo;  // the toolbox demo's errors (mbeModelErrorDef)
    demo.errors.kinds = {ModelErrors::Kind::gravity, ModelErrors::Kind::initialPosition};
    demo.name = "gravity+initial_position";
    demo.path = "/model_errors";
    e.modelErrors.push_back(demo);
  }
}

/// "sensor_sets", named apart; returns their names.
std::vector<std::string> readSensorSets(const json& document, const Where& root, Experiment& e) {
  std::vector<std::string> setNames;
  const Where setsAt = root.child("sensor_sets");
  const json& sets = require(document, root, "sensor_sets", "a non-empty array of sensor sets");
  requireArray(sets, setsAt, "a non-empty array of sensor sets", true);
  for (std::size_t i = 0; i < sets.size(); ++i) {
    e.sensorSets.push_back(readSensorSet(sets[i], setsAt.child(i), e.dt));
    const auto& name = e.sensorSets.back().name;
    if (std::find(setNames.begin(), setNames.end(), name) != setNames.end())
      setsAt.child(i).child("name").fail("expected a name no other sensor set has, got \"" + name + "\"");
    setNames.push_back(name);
  }
  return setNames;
}

/// Every label of an override's "std_scale" names a sensor of each of its sets.
void checkOverrideScales(const FilterEntry& filter, const std::vector<SensorSetEntry>& sets, const std::string& file) {
  for (const auto& o : filter.overrides)
    for (const auto& [label, scale] : o.stdScale)
      for (const auto& name : o.sensorSets) {
        const auto set = std::find_if(sets.begin(), sets.end(), [&](const SensorSetEntry& s) { return s.name == name; });
        std::vector<std::string> labels;
        for (const auto& sensor : set->sensors) labels.push_back(sensor.label);
        if (std::find(labels.begin(), labels.end(), label) != labels.end()) continue;
        std::string list;
        for (const auto& l : labels) list += (list.empty() ? "\"" : ", \"") + l + "\"";
        const std::string nearest = JsonReader::nearest(label, labels);
        Where{file, o.path + "/std_scale"}.fail("expected the label of a sensor of set \"" + name + "\" (" + list +
                                                "), got \"" + label + "\"" +
                                                (nearest.empty() ? "" : "; did you mean \"" + nearest + "\"?"));
      }
}

/// "filters", named apart, each on sensor sets of `setNames`.
void readFilters(const json& document, const Where& root, const std::vector<std::string>& setNames, Experiment& e) {
  const Where filtersAt = root.child("filters");
  const json& filters = require(document, root, "filters", "a non-empty array of filters");
  requireArray(filters, filtersAt, "a non-empty array of filters", true);
  std::set<std::string> filterNames;
  for (std::size_t i = 0; i < filters.size(); ++i) {
    e.filters.push_back(readFilter(filters[i], filtersAt.child(i), setNames, e.directory));
    checkOverrideScales(e.filters.back(), e.sensorSets, root.file);
    if (!filterNames.insert(e.filters.back().name).second)
      filtersAt.child(i).fail("expected a filter \"name\" no other filter has, got \"" +
                              e.filters.back().name + "\" (give each entry of the same plugin its own \"name\")");
  }
}

/// "log": a recorded log replayed instead of simulated readings (one repetition).
void readLog(const json& document, const Where& root, Experiment& e) {
  if (const json* log = find(document, "log")) {
    const Where at = root.child("log");
    requireObject(*log, at, "an object {\"file\": ..., \"truth\": true|false}");
    checkKeys(*log, at, {"file", "truth", "note", "time_column", "time_origin_s", "output_truth",
                         "repeated_readings"});
    readLogClock(*log, at, e.log);
    json name = readString(require(*log, at, "file", "the recorded log's CSV file"), at.child("file"));
    substituteDirectory(name, e.directory);
    std::filesystem::path path(name.get<std::string>());
    if (path.is_relative()) path = std::filesystem::path(e.directory) / path;
    e.log.enabled = true;
    e.log.file = path.lexically_normal().string();
    e.log.truth = optionalBoolean(*log, at, "truth", false);
    if (e.repetitions != 1)
      root.child("repetitions").fail("expected 1 with a \"log\" (a log holds one realisation of the readings), got " +
                                     std::to_string(e.repetitions));
  }
}

/// A filter model of its own only where no DOF truth scores it.
void checkFilterModels(const Where& root, const Experiment& e) {
  for (const auto& filter : e.filters)
    if (!filter.modelPlugin.empty() && (!e.log.enabled || e.log.truth))
      Where{root.file, filter.path + "/model"}.fail(
          "expected a filter model of its own only with a \"log\" without DOF truth (\"truth\": false; its runs "
          "are scored by the model outputs of \"output_truth\"): its DOFs are not the true model's");
}

/// "${experiment_dir}" in the plugins' string parameters: files named next to the experiment.
void substituteExperimentDirectory(Experiment& e) {
  substituteDirectory(e.modelParameters, e.directory);
  substituteDirectory(e.modelTruthParameters, e.directory);
  for (auto& set : e.sensorSets)
    for (auto& sensor : set.sensors) {
      substituteDirectory(sensor.parameters, e.directory);
      substituteDirectory(sensor.truthParameters, e.directory);
    }
  for (auto& filter : e.filters) {
    substituteDirectory(filter.parameters, e.directory);
    substituteDirectory(filter.modelParameters, e.directory);
    for (auto& o : filter.overrides) substituteDirectory(o.parameters, e.directory);
  }
}

/// "output": plots and history CSVs.
void readOutput(const json& document, const Where& root, Experiment& e) {
  if (const json* output = find(document, "output")) {
    const Where at = root.child("output");
    requireObject(*output, at, "an object {\"plots\": ..., \"history_csv\": ...}");
    checkKeys(*output, at, {"plots", "history_csv"});
    e.output.plots = optionalBoolean(*output, at, "plots", e.output.plots);
    e.output.historyCsv = optionalBoolean(*output, at, "history_csv", e.output.historyCsv);
  }
}

}  // namespace

Experiment parseExperiment(const json& document, const std::string& file) {
  const Where root{file, ""};
  if (!document.is_object())
    throw InputError(file + ": expected a JSON object at the top level, got " + describe(document));
  checkKeys(document, root,
            {"name", "note", "model", "model_errors", "sensor_sets", "filters", "dt", "duration",
             "repetitions", "seed", "timing_repetitions", "truth_formulation", "output", "log"});
  Experiment e;
  e.file = file;
  e.name = readString(require(document, root, "name", "the study's name"), root.child("name"));
  e.note = optionalString(document, root, "note");
  readModelSection(document, root, e);
  readSteps(document, root, e);
  readModelErrors(document, root, e);
  const std::vector<std::string> setNames = readSensorSets(document, root, e);
  readFilters(document, root, setNames, e);
  readLog(document, root, e);
  checkFilterModels(root, e);
  substituteExperimentDirectory(e);
  readOutput(document, root, e);
  checkGridSize(e, root);
  return e;
}

json Experiment::toJson() const {
  json out = json::object();
  out["name"] = name;
  if (!note.empty()) out["note"] = note;
  out["model"] = {{"plugin", modelPlugin}, {"parameters", modelParameters}};
  if (modelTruthParameters.is_object()) out["model"]["truth_parameters"] = modelTruthParameters;
  if (log.enabled) {
    out["log"] = {{"file", log.file},
                  {"truth", log.truth},
                  {"time_column", log.timeColumn},
                  {"time_origin_s", log.timeOrigin},
                  {"repeated_readings", log.dropRepeatedReadings ? "drop" : "keep"}};
    if (!log.outputTruth.empty()) {
      json truth = json::object();
      for (const auto& [outputName, column] : log.outputTruth) truth[outputName] = column;
      out["log"]["output_truth"] = truth;
    }
  }
  json errors = json::array();
  for (const auto& m : modelErrors) {
    json kinds = json::array();
    for (const auto kind : m.errors.kinds) kinds.push_back(ModelErrors::name(kind));
    errors.push_back({{"name", m.name}, {"kinds", kinds}, {"scale", m.errors.scale}});
  }
  out["model_errors"] = errors;
  json sets = json::array();
  for (const auto& s : sensorSets) {
    json sensors = json::array();
    for (const auto& sensor : s.sensors) {
      json item = sensor.parameters;
      item["plugin"] = sensor.plugin;
      if (!sensor.stdScale.empty()) item["std_scale"] = stdScaleToJson(sensor.stdScale);
      if (sensor.truthParameters.is_object()) item["truth_parameters"] = sensor.truthParameters;
      item["label"] = sensor.label;
      if (!sensor.logColumns.empty()) {
        item["log_columns"] = json::array();
        for (const auto& column : sensor.logColumns)
          item["log_columns"].push_back(column.empty() ? json(nullptr) : json(column));
      }
      if (sensor.gateChi2 > 0.0) item["gate_chi2"] = sensor.gateChi2;
      sensors.push_back(item);
    }
    json set = {{"name", s.name}, {"sensors", sensors}};
    if (!s.note.empty()) set["note"] = s.note;
    sets.push_back(set);
  }
  out["sensor_sets"] = sets;
  json filterList = json::array();
  for (const auto& f : filters) {
    json item = {{"name", f.name}, {"plugin", f.plugin}, {"parameters", f.parameters}};
    if (!f.modelPlugin.empty()) item["model"] = {{"plugin", f.modelPlugin}, {"parameters", f.modelParameters}};
    if (!f.sensorSets.empty()) item["sensor_sets"] = f.sensorSets;
    if (!f.overrides.empty()) {
      json overrides = json::array();
      for (const auto& o : f.overrides) {
        json entry = {{"sensor_sets", o.sensorSets}, {"parameters", o.parameters}};
        if (!o.stdScale.empty()) entry["std_scale"] = o.stdScaleJson();
        if (!o.note.empty()) entry["note"] = o.note;
        overrides.push_back(entry);
      }
      item["overrides"] = overrides;
    }
    if (!f.note.empty()) item["note"] = f.note;
    filterList.push_back(item);
  }
  out["filters"] = filterList;
  out["dt"] = dt;
  out["duration"] = duration;
  out["repetitions"] = repetitions;
  out["seed"] = seed;
  out["timing_repetitions"] = timingRepetitions;
  out["truth_formulation"] = truthFormulation;
  out["output"] = {{"plots", output.plots}, {"history_csv", output.historyCsv}};
  return out;
}

Experiment readExperimentFile(const std::string& path) {
  return parseExperiment(readStrictJsonFile(path), path);
}

}  // namespace mbobs::runner

// The options of `mbobs tune` checked against the experiment and its plugins, and resolved into
// a TunePlan: which filter, set and keys, their bounds and starting values, and the seeds.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "mbobs/error.hpp"
#include "mbobs/json_reader.hpp"
#include "mbobs/runner/instantiate.hpp"
#include "mbobs/runner/tuning.hpp"

namespace mbobs::runner {
namespace {

constexpr double kStdScaleLower = 0.1, kStdScaleUpper = 10.0;
constexpr const char* kStdScalePrefix = "std_scale:";
constexpr int kMaxBudget = 100000;
constexpr int kMaxTuneRepetitions = 10000;

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

std::string shortNumber(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

int filterIndex(const Experiment& e, const std::string& name) {
  std::vector<std::string> names;
  for (std::size_t f = 0; f < e.filters.size(); ++f) {
    if (e.filters[f].name == name) return static_cast<int>(f);
    names.push_back(e.filters[f].name);
  }
  const std::string nearest = JsonReader::nearest(name, names);
  throw InputError("--filter: expected the name of a filter of " + e.file + " (" + joined(names) + "), got '" + name +
                   "'" + (nearest.empty() ? "" : "; did you mean '" + nearest + "'?"));
}

int setIndex(const Experiment& e, const FilterEntry& filter, const std::string& name) {
  std::vector<std::string> names;
  for (const auto& set : e.sensorSets)
    if (filter.runsOn(set.name)) names.push_back(set.name);
  const int s = e.sensorSetIndex(name);
  if (s >= 0 && filter.runsOn(name)) return s;
  const std::string nearest = JsonReader::nearest(name, names);
  throw InputError("--sensor-set: expected a sensor set that filter '" + filter.name + "' runs on (" + joined(names) +
                   "), got '" + name + "'" + (nearest.empty() ? "" : "; did you mean '" + nearest + "'?"));
}

/// The parameters filter `f` resolves to on set `s`, and what it declares tunable.
struct FilterFacts {
  nlohmann::json resolved;
  std::vector<TunableParameter> tunable;
};

FilterFacts filterFacts(const Experiment& e, int f, int s, bool referenceTuning) {
  const StudyFactory factory(e, referenceTuning);
  factory.requirePlugin(PluginKind::filter, e.filters[static_cast<std::size_t>(f)].plugin,
                        e.filters[static_cast<std::size_t>(f)].path + "/plugin");
  const auto bad = factory.filterModel(0, f);
  const auto sensors = factory.sensors(*bad, s, StudyFactory::Side::filter);
  const auto setup = factory.filterSetup(*bad, sensors, f, s);
  auto filter = factory.filter(f);
  FilterFacts facts;
  facts.tunable = filter->tunableParameters();
  filter->initialize(setup);
  facts.resolved = filter->resolvedParameters();
  return facts;
}

/// The value of `key` in resolved parameters: a number, or a per-DOF object's "default".
double resolvedValue(const nlohmann::json& resolved, const std::string& key) {
  if (!resolved.contains(key)) return std::nan("");
  const auto& value = resolved[key];
  if (value.is_number()) return value.get<double>();
  if (value.is_object() && value.contains("default") && value["default"].is_number()) return value["default"].get<double>();
  return std::nan("");
}

int sensorIndex(const SensorSetEntry& set, const std::string& label) {
  std::vector<std::string> labels;
  for (std::size_t k = 0; k < set.sensors.size(); ++k) {
    if (set.sensors[k].label == label) return static_cast<int>(k);
    labels.push_back(set.sensors[k].label);
  }
  throw InputError("--params: std_scale:" + label + ": expected a sensor of set '" + set.name + "' (" +
                   joined(labels) + "), got '" + label + "'");
}

/// The one κ `scale` gives every channel of sensor `label` (1 if none); `where` is its JSON path.
double stdScaleStart(const std::vector<double>& scale, const std::string& label, const std::string& where) {
  if (scale.empty()) return 1.0;
  if (std::all_of(scale.begin(), scale.end(), [&](double k) { return k == scale[0]; })) return scale[0];
  throw InputError("--params: std_scale:" + label + ": the std_scale differs per channel (" + where +
                   "); tuning searches one value for all its channels");
}

/// The start of each searched κ from the override's std_scale, where it has one for the sensor.
void startFromOverrideScale(const SensorSetEntry& set, const TuningOverride& o, std::vector<TuneParameter>& parameters) {
  for (auto& p : parameters) {
    if (p.sensor < 0) continue;
    const std::string& label = set.sensors[static_cast<std::size_t>(p.sensor)].label;
    const auto own = o.stdScale.find(label);
    if (own != o.stdScale.end()) p.start = stdScaleStart(own->second, label, o.path + "/std_scale/" + label);
  }
}

std::vector<TuneParameter> searchedParameters(const Experiment& e, const TunePlan& plan, const FilterFacts& facts) {
  const auto& options = plan.options;
  const auto& set = e.sensorSets[static_cast<std::size_t>(plan.sensorSet)];
  std::vector<std::string> keys = options.parameters;
  std::vector<std::string> declared;
  for (const auto& t : facts.tunable) declared.push_back(t.key);
  if (keys.empty()) keys = declared;
  if (keys.empty())
    throw InputError("--params: filter '" + e.filters[static_cast<std::size_t>(plan.filter)].name +
                     "' declares no tunable parameter; name them (std_scale:LABEL for a sensor's scale)");
  std::vector<TuneParameter> out;
  for (const auto& key : keys) {
    if (std::any_of(out.begin(), out.end(), [&](const TuneParameter& p) { return p.key == key; }))
      throw InputError("--params: '" + key + "' is given twice");
    TuneParameter p;
    p.key = key;
    if (key.rfind(kStdScalePrefix, 0) == 0) {
      p.sensor = sensorIndex(set, key.substr(std::string(kStdScalePrefix).size()));
      p.lower = kStdScaleLower;
      p.upper = kStdScaleUpper;
      const SensorEntry& sensor = set.sensors[static_cast<std::size_t>(p.sensor)];
      p.start = stdScaleStart(sensor.stdScale, sensor.label, sensor.path + "/std_scale");
    } else {
      const auto it = std::find_if(facts.tunable.begin(), facts.tunable.end(), [&](const auto& t) { return t.key == key; });
      if (it == facts.tunable.end()) {
        const std::string nearest = JsonReader::nearest(key, declared);
        throw InputError("--params: '" + key + "' is not a tunable parameter of filter '" +
                         e.filters[static_cast<std::size_t>(plan.filter)].name + "' (" + joined(declared) +
                         "; or std_scale:LABEL for a sensor of the set)" +
                         (nearest.empty() ? "" : "; did you mean '" + nearest + "'?"));
      }
      p.lower = it->lower;
      p.upper = it->upper;
      p.start = resolvedValue(facts.resolved, key);
    }
    out.push_back(p);
  }
  return out;
}

void applyBounds(const std::vector<TuneBounds>& bounds, std::vector<TuneParameter>& parameters) {
  for (const auto& b : bounds) {
    const auto it = std::find_if(parameters.begin(), parameters.end(), [&](const auto& p) { return p.key == b.key; });
    if (it == parameters.end())
      throw InputError("--bounds: '" + b.key + "' is not a searched parameter (searched: " + [&] {
        std::vector<std::string> keys;
        for (const auto& p : parameters) keys.push_back(p.key);
        return joined(keys);
      }() + ")");
    if (!(std::isfinite(b.lower) && std::isfinite(b.upper) && b.lower > 0.0))
      throw InputError("--bounds: " + b.key + ": expected bounds > 0 (the search runs on a log scale), got " +
                       shortNumber(b.lower) + ":" + shortNumber(b.upper));
    if (!(b.upper > b.lower))
      throw InputError("--bounds: " + b.key + ": expected LO < HI, got an empty range " + shortNumber(b.lower) + ":" +
                       shortNumber(b.upper));
    it->lower = b.lower;
    it->upper = b.upper;
  }
  for (auto& p : parameters) {
    if (!std::isfinite(p.start) || p.start < 0.0) p.start = p.lower;  // not a number in force: none to keep
    p.searchStart = std::clamp(p.start, p.lower, p.upper);
    p.clamped = p.searchStart != p.start;
  }
}

/// Refuses an objective whose truth the input lacks (what can be told before running).
void checkObjective(const Experiment& e, const TunePlan& plan) {
  const auto& objective = plan.options.objective;
  const bool dofTruth = !e.log.enabled || e.log.truth;
  if ((objective.kind == TuneObjective::Kind::rmse || objective.kind == TuneObjective::Kind::weighted ||
       objective.kind == TuneObjective::Kind::nees) &&
      !dofTruth) {
    std::vector<std::string> outputs;
    for (const auto& [output, column] : e.log.outputTruth) outputs.push_back("output:" + output);
    throw InputError("--objective " + objective.name() + ": needs the truth of the DOFs, and the log " + e.log.file +
                     " has none (\"truth\": false); use nis" + (outputs.empty() ? "" : " or " + joined(outputs)));
  }
  if (objective.kind != TuneObjective::Kind::output) return;
  const StudyFactory factory(e, true);
  const auto outputs = factory.filterModel(0, plan.filter)->outputNames();
  if (std::find(outputs.begin(), outputs.end(), objective.output) == outputs.end())
    throw InputError("--objective " + objective.name() + ": expected an output of the filter's model (" +
                     joined(outputs) + "), got '" + objective.output + "'");
  if (!e.log.enabled) return;
  std::vector<std::string> referenced;
  for (const auto& [output, column] : e.log.outputTruth) referenced.push_back(output);
  if (std::find(referenced.begin(), referenced.end(), objective.output) == referenced.end())
    throw InputError("--objective " + objective.name() + ": the log " + e.log.file + " has no reference of '" +
                     objective.output + "' (output_truth: " + joined(referenced) + ")");
}

void checkCounts(const TuneOptions& o) {
  if (o.budget < 1 || o.budget > kMaxBudget)
    throw InputError("--budget: expected a number of evaluations from 1 to " + std::to_string(kMaxBudget) + ", got " +
                     std::to_string(o.budget));
  if (o.repetitions < 0 || o.repetitions > kMaxTuneRepetitions)
    throw InputError("--repetitions: expected 1 to " + std::to_string(kMaxTuneRepetitions) +
                     " (0 or none: the experiment's), got " + std::to_string(o.repetitions));
  if (o.heldOut < 0 || o.heldOut > kMaxTuneRepetitions)
    throw InputError("--held-out: expected 0 to " + std::to_string(kMaxTuneRepetitions) + " repetitions, got " +
                     std::to_string(o.heldOut));
}

std::vector<RunSpec> runs(const Experiment& e, const TunePlan& plan, int firstRepetition, int count) {
  std::vector<RunSpec> out;
  for (std::size_t m = 0; m < e.modelErrors.size(); ++m)
    for (int r = firstRepetition; r < firstRepetition + count; ++r) {
      RunSpec spec;
      spec.index = static_cast<int>(out.size());
      spec.modelError = static_cast<int>(m);
      spec.sensorSet = plan.sensorSet;
      spec.filter = plan.filter;
      spec.repetition = r;
      spec.seed = repetitionSeed(e.seed, r);
      out.push_back(spec);
    }
  return out;
}

}  // namespace

TunePlan planTuning(const Experiment& e, const TuneOptions& options) {
  checkCounts(options);
  TunePlan plan;
  plan.options = options;
  plan.filter = filterIndex(e, options.filter);
  const auto& filter = e.filters[static_cast<std::size_t>(plan.filter)];
  plan.sensorSet = setIndex(e, filter, options.sensorSet);
  checkObjective(e, plan);
  const FilterFacts facts = filterFacts(e, plan.filter, plan.sensorSet, options.referenceTuning);
  plan.parameters = searchedParameters(e, plan, facts);
  applyBounds(options.bounds, plan.parameters);

  const auto& setName = e.sensorSets[static_cast<std::size_t>(plan.sensorSet)].name;
  const TuningOverride* existing = filter.overrideFor(setName);
  if (existing != nullptr && !options.referenceTuning) {
    plan.start = *existing;
    startFromOverrideScale(e.sensorSets[static_cast<std::size_t>(plan.sensorSet)], *existing, plan.parameters);
  }
  if (existing != nullptr && options.referenceTuning) {
    const FilterFacts tuned = filterFacts(e, plan.filter, plan.sensorSet, false);
    std::vector<TuneParameter> handFound = plan.parameters;
    startFromOverrideScale(e.sensorSets[static_cast<std::size_t>(plan.sensorSet)], *existing, handFound);
    std::vector<double> values;
    for (const auto& p : handFound) values.push_back(p.sensor >= 0 ? p.start : resolvedValue(tuned.resolved, p.key));
    plan.overrideValues = values;
    plan.handFound = *existing;
  }

  // A recorded log is one realisation: its readings do not depend on the seed.
  const int repetitions = e.log.enabled ? 1 : (options.repetitions > 0 ? options.repetitions : e.repetitions);
  plan.options.repetitions = repetitions;
  if (e.log.enabled) plan.options.heldOut = 0;
  plan.tuningRuns = runs(e, plan, 0, repetitions);
  plan.heldOutRuns = runs(e, plan, repetitions, plan.options.heldOut);
  return plan;
}

std::string TuneObjective::name() const {
  switch (kind) {
    case Kind::rmse: return "rmse";
    case Kind::weighted: return "rmse:" + shortNumber(weights[0]) + "," + shortNumber(weights[1]) + "," + shortNumber(weights[2]);
    case Kind::output: return "output:" + output;
    case Kind::nees: return "nees";
    case Kind::nis: return "nis";
  }
  return "rmse";
}

TuneObjective TuneObjective::parse(const std::string& text, const std::string& option) {
  TuneObjective o;
  const auto fail = [&](const std::string& why) -> TuneObjective {
    throw InputError(option + ": expected rmse, rmse:WP,WV,WA, output:NAME, nees or nis" + why + ", got '" + text + "'");
  };
  if (text == "rmse") return o;
  if (text == "nees" || text == "nis") {
    o.kind = text == "nees" ? Kind::nees : Kind::nis;
    return o;
  }
  if (text.rfind("output:", 0) == 0) {
    o.kind = Kind::output;
    o.output = text.substr(7);
    return o.output.empty() ? fail(" (NAME an output of the model)") : o;
  }
  if (text.rfind("rmse:", 0) != 0) return fail("");
  o.kind = Kind::weighted;
  std::istringstream in(text.substr(5));
  std::string item;
  int count = 0;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double w = std::strtod(item.c_str(), &end);
    if (count >= 3 || item.empty() || *end != '\0' || !std::isfinite(w) || w < 0.0)
      return fail(" (three weights >= 0, of the position, velocity and acceleration RMSE)");
    o.weights[count++] = w;
  }
  if (count != 3 || o.weights[0] + o.weights[1] + o.weights[2] <= 0.0)
    return fail(" (three weights >= 0, not all 0, of the position, velocity and acceleration RMSE)");
  return o;
}

}  // namespace mbobs::runner

#include "mbobs/runner/instantiate.hpp"

#include <new>
#include <set>

#include "json_path.hpp"
#include "mbobs/runner/grid.hpp"
#include "mbobs/runner/recorded_log.hpp"
#include "mbobs/error.hpp"
#include "mbobs/estimation.hpp"
#include "mbobs/json_reader.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/registry.hpp"
#include "mbobs/simulation.hpp"
#include "mbobs/text.hpp"

namespace mbobs::runner {
namespace {

/// Runs f; an mbobs error it throws gets "FILE: PATH: " (and `context`) in front, same type.
template <class F>
auto located(const Where& where, const std::string& context, F&& f) {
  const std::string prefix = where.text() + ": " + (context.empty() ? "" : context + ": ");
  try {
    return f();
  } catch (const InputError& e) {
    throw InputError(prefix + e.what());
  } catch (const NumericalError& e) {
    throw NumericalError(prefix + e.what());
  } catch (const PluginError& e) {
    throw PluginError(prefix + e.what());
  } catch (const std::bad_alloc&) {
    // The sizes a model accepts (4096 links of a chain) may be more than its dense matrices, or a
    // filter's, fit in this machine's memory: say which object it was.
    throw InputError(prefix + "out of memory while creating it (the model is too large for the memory there is, "
                              "or the memory limit too low)");
  }
}

const char* kindWord(PluginKind kind) {
  switch (kind) {
    case PluginKind::model: return "model";
    case PluginKind::sensor: return "sensor";
    case PluginKind::filter: return "filter";
  }
  return "plugin";
}

}  // namespace

StudyFactory::StudyFactory(const Experiment& experiment, bool referenceTuning)
    : experiment_(experiment), referenceTuning_(referenceTuning) {}

void StudyFactory::requirePlugin(PluginKind kind, const std::string& name,
                                 const std::string& path) const {
  std::vector<std::string> names;
  for (const auto& plugin : PluginRegistry::instance().plugins())
    if (plugin.kind == kind) {
      if (plugin.name == name) return;
      names.push_back(plugin.name);
    }
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  const std::string nearest = JsonReader::nearest(name, names);
  std::string folders;
  for (const auto& folder : PluginRegistry::instance().searchPaths())
    folders += (folders.empty() ? "" : ", ") + folder;
  Where{experiment_.file, path}.fail(
      std::string("expected the name of a ") + kindWord(kind) + " plugin (" +
      (list.empty() ? "none found" : list) + "), got \"" + name + "\"" +
      (nearest.empty() ? "" : "; did you mean '" + nearest + "'?") + " (searched: " + folders + ")");
}

std::unique_ptr<Model> StudyFactory::truthModel() const {
  const bool different = experiment_.modelTruthParameters.is_object();
  const Where at{experiment_.file, different ? "/model/truth_parameters" : "/model"};
  return located(at, different ? "the true model" : "", [&] {
    return PluginRegistry::instance().createModel(experiment_.modelPlugin, experiment_.truthModelParameters());
  });
}

int StudyFactory::modelSlot(int filter) const {
  if (filter < 0) return 0;
  return experiment_.filters[static_cast<std::size_t>(filter)].modelPlugin.empty() ? 0 : 1 + filter;
}

const std::string& StudyFactory::modelPlugin(int filter) const {
  const int slot = modelSlot(filter);
  return slot == 0 ? experiment_.modelPlugin : experiment_.filters[static_cast<std::size_t>(slot - 1)].modelPlugin;
}

std::unique_ptr<Model> StudyFactory::filterModel(int modelError, int filter) const {
  const int slot = modelSlot(filter);
  const FilterEntry* own = slot == 0 ? nullptr : &experiment_.filters[static_cast<std::size_t>(slot - 1)];
  const auto base = located(Where{experiment_.file, own ? own->path + "/model" : "/model"}, "", [&] {
    return own ? PluginRegistry::instance().createModel(own->modelPlugin, own->modelParameters)
               : PluginRegistry::instance().createModel(experiment_.modelPlugin, experiment_.modelParameters);
  });
  const auto& entry = experiment_.modelErrors[static_cast<std::size_t>(modelError)];
  return located(Where{experiment_.file, entry.path}, "", [&] { return base->withErrors(entry.errors); });
}

SensorSet StudyFactory::sensors(const Model& model, int set, Side side) const {
  const auto& entry = experiment_.sensorSets[static_cast<std::size_t>(set)];
  SensorSet out;
  for (const auto& sensor : entry.sensors) {
    const bool truthSide = side == Side::truth && sensor.truthParameters.is_object();
    const nlohmann::json parameters = truthSide ? sensor.truthSideParameters() : sensor.parameters;
    out.add(located(Where{experiment_.file, truthSide ? sensor.path + "/truth_parameters" : sensor.path},
                    truthSide ? "the truth-side sensor" : "", [&] {
      try {
        return PluginRegistry::instance().createSensor(sensor.plugin, model, parameters);
      } catch (const InputError& e) {
        // The plugin sees only its own keys; a misspelt key of mbobs's own ("std_scale",
        // "plugin", ...) reaches it as unknown, and only mbobs can suggest the right one.
        const std::string what = e.what();
        for (const auto& item : parameters.items()) {
          const std::string nearest = JsonReader::nearest(
              item.key(), {"std_scale", "plugin", "truth_parameters", "label", "log_columns", "gate_chi2"});
          if (!nearest.empty() && what.find("unknown key '" + escapeControlBytes(item.key()) + "'") != std::string::npos &&
              what.find("did you mean") == std::string::npos)
            throw InputError(what + "; did you mean '" + nearest + "'? (read by mbobs, not by the sensor)");
        }
        throw;
      }
    }));
  }
  return out;
}

Eigen::VectorXd StudyFactory::gateChi2(const SensorSet& sensors, int set) const {
  const auto& entry = experiment_.sensorSets[static_cast<std::size_t>(set)];
  Eigen::VectorXd gate = Eigen::VectorXd::Zero(sensors.dimension());
  for (std::size_t k = 0; k < entry.sensors.size() && k < sensors.size(); ++k)
    gate.segment(sensors.offset(k), sensors[k].dimension()).setConstant(entry.sensors[k].gateChi2);
  return gate;
}

std::vector<std::string> StudyFactory::logColumns(const SensorSet& sensors, int set) const {
  const auto& entry = experiment_.sensorSets[static_cast<std::size_t>(set)];
  std::vector<std::string> out;
  for (std::size_t k = 0; k < entry.sensors.size() && k < sensors.size(); ++k) {
    const auto& sensor = entry.sensors[k];
    const int d = sensors[k].dimension();
    if (!sensor.logColumns.empty() && static_cast<int>(sensor.logColumns.size()) != d)
      Where{experiment_.file, sensor.path + "/log_columns"}.fail(
          "expected " + std::to_string(d) + " column name" + (d == 1 ? "" : "s") + " (the sensor has " +
          std::to_string(d) + " channel" + (d == 1 ? "" : "s") + "), got " + std::to_string(sensor.logColumns.size()));
    for (int c = 0; c < d; ++c)
      out.push_back(sensor.logColumns.empty() ? sensor.label + "/" + std::to_string(c)
                                              : sensor.logColumns[static_cast<std::size_t>(c)]);
  }
  return out;
}

namespace {

/// FilterSetup::gateChi2 was added to the core at the same time as this runner feature; a build
/// without it refuses a study that asks for a gate rather than running it ungated. No gate on
/// any channel is passed as an empty vector (filters that cannot gate refuse a non-empty one).
template <class Setup>
void setGates(Setup& setup, const Eigen::VectorXd& gate, const Where& where) {
  if (!(gate.array() > 0.0).any()) return;
  if constexpr (requires { setup.gateChi2 = gate; }) {
    setup.gateChi2 = gate;
  } else {
    where.fail("gate_chi2: this build's filters take no gate (FilterSetup has no gateChi2)");
  }
}

}  // namespace

FilterSetup StudyFactory::filterSetup(const Model& filterModel, const SensorSet& filterSensors, int filter,
                                      int set) const {
  const Eigen::VectorXd kappa = stdScale(filterSensors, set, filter);
  FilterSetup setup = makeFilterSetup(filterModel, filterSensors, kappa, experiment_.dt, filterParameters(filter, set));
  setGates(setup, gateChi2(filterSensors, set),
           Where{experiment_.file, experiment_.sensorSets[static_cast<std::size_t>(set)].path});
  return setup;
}

namespace {

/// κ `scale` (1 value or one per channel) into the `d` channels of kappa from `offset`; `where`
/// names it in the error.
void placeScale(const std::vector<double>& scale, int offset, int d, Eigen::VectorXd& kappa, const Where& where) {
  if (scale.size() == 1) {
    kappa.segment(offset, d).setConstant(scale[0]);
  } else if (static_cast<int>(scale.size()) == d) {
    for (int c = 0; c < d; ++c) kappa[offset + c] = scale[static_cast<std::size_t>(c)];
  } else {
    where.fail((d == 1 ? std::string("expected 1 value (the sensor has 1 channel)")
                       : "expected 1 value or " + std::to_string(d) + " (the sensor has " + std::to_string(d) + " channels)") +
               ", got " + std::to_string(scale.size()) + " values");
  }
}

}  // namespace

Eigen::VectorXd StudyFactory::stdScale(const SensorSet& sensors, int set, int filter) const {
  const auto& entry = experiment_.sensorSets[static_cast<std::size_t>(set)];
  const TuningOverride* tuning =
      filter < 0 || referenceTuning_ ? nullptr
                                     : experiment_.filters[static_cast<std::size_t>(filter)].overrideFor(entry.name);
  Eigen::VectorXd kappa = Eigen::VectorXd::Ones(sensors.dimension());
  for (std::size_t k = 0; k < entry.sensors.size() && k < sensors.size(); ++k) {
    const auto& sensor = entry.sensors[k];
    const std::vector<double>* scale = &sensor.stdScale;
    Where where{experiment_.file, sensor.path + "/std_scale"};
    if (tuning != nullptr)
      if (const auto own = tuning->stdScale.find(sensor.label); own != tuning->stdScale.end()) {
        scale = &own->second;
        where.path = tuning->path + "/std_scale/" + escapePointer(sensor.label);
      }
    if (!scale->empty()) placeScale(*scale, sensors.offset(k), sensors[k].dimension(), kappa, where);
  }
  return kappa;
}

bool StudyFactory::tuned(int filter, int set) const {
  if (referenceTuning_) return false;
  const auto& f = experiment_.filters[static_cast<std::size_t>(filter)];
  return f.overrideFor(experiment_.sensorSets[static_cast<std::size_t>(set)].name) != nullptr;
}

nlohmann::json StudyFactory::filterParameters(int filter, int set) const {
  const auto& f = experiment_.filters[static_cast<std::size_t>(filter)];
  nlohmann::json parameters = f.parameters;
  if (referenceTuning_) return parameters;
  if (const auto* o = f.overrideFor(experiment_.sensorSets[static_cast<std::size_t>(set)].name))
    for (const auto& item : o->parameters.items()) parameters[item.key()] = item.value();
  return parameters;
}

std::unique_ptr<Filter> StudyFactory::filter(int filter) const {
  const auto& f = experiment_.filters[static_cast<std::size_t>(filter)];
  return located(Where{experiment_.file, f.path + "/plugin"}, "",
                 [&] { return PluginRegistry::instance().createFilter(f.plugin); });
}

namespace {

/// The checks of validateObjects for model error `m` on the model of `slot` (StudyFactory::
/// modelSlot): every sensor set on it and every filter that runs on that model.
void validateOnModel(const StudyFactory& factory, const Model& truth, int m, int slot, ValidationSummary& summary) {
  const Experiment& e = factory.experiment();
  const auto bad = factory.filterModel(m, slot - 1);
  const Where errorAt{e.file, e.modelErrors[static_cast<std::size_t>(m)].path};
  for (std::size_t s = 0; s < e.sensorSets.size(); ++s) {
    const auto& set = e.sensorSets[s];
    const auto filterSensors = factory.sensors(*bad, static_cast<int>(s), StudyFactory::Side::filter);
    const auto truthSensors = factory.sensors(truth, static_cast<int>(s), StudyFactory::Side::truth);
    for (std::size_t k = 0; k < truthSensors.size(); ++k)
      if (truthSensors[k].dimension() != filterSensors[k].dimension())
        Where{e.file, set.sensors[k].path + "/truth_parameters"}.fail(
            "the truth-side sensor has " + std::to_string(truthSensors[k].dimension()) +
            " channels, the filter's " + std::to_string(filterSensors[k].dimension()) +
            " (truth_parameters must not change the channels)");
    factory.stdScale(filterSensors, static_cast<int>(s));
    factory.logColumns(filterSensors, static_cast<int>(s));
    for (std::size_t f = 0; f < e.filters.size(); ++f) {
      const auto& filter = e.filters[f];
      if (!filter.runsOn(set.name) || factory.modelSlot(static_cast<int>(f)) != slot) continue;
      factory.stdScale(filterSensors, static_cast<int>(s), static_cast<int>(f));
      const bool tuned = factory.tuned(static_cast<int>(f), static_cast<int>(s));
      const auto parameters = factory.filterParameters(static_cast<int>(f), static_cast<int>(s));
      const std::string parametersPath =
          (tuned ? filter.overrideFor(set.name)->path : filter.path) + "/parameters";
      const auto setup = located(errorAt, "the initial state of the filter's model", [&] {
        return factory.filterSetup(*bad, filterSensors, static_cast<int>(f), static_cast<int>(s));
      });
      auto instance = factory.filter(static_cast<int>(f));
      located(Where{e.file, parametersPath},
              "filter '" + filter.name + "' on sensor set '" + set.name + "'",
              [&] { instance->initialize(setup); });
      summary.resolvedFilters.push_back({{"filter", filter.name},
                                         {"plugin", filter.plugin},
                                         {"sensor_set", set.name},
                                         {"model_error", e.modelErrors[static_cast<std::size_t>(m)].name},
                                         {"tuned", tuned},
                                         {"parameters", instance->resolvedParameters()}});
      if (slot != 0) summary.resolvedFilters.back()["model"] = filter.modelPlugin;
    }
  }
}

}  // namespace

ValidationSummary validateObjects(const Experiment& e, bool referenceTuning) {
  const StudyFactory factory(e, referenceTuning);
  factory.requirePlugin(PluginKind::model, e.modelPlugin, "/model/plugin");
  for (const auto& set : e.sensorSets)
    for (const auto& sensor : set.sensors)
      factory.requirePlugin(PluginKind::sensor, sensor.plugin, sensor.path + "/plugin");
  for (const auto& filter : e.filters) {
    factory.requirePlugin(PluginKind::filter, filter.plugin, filter.path + "/plugin");
    if (!filter.modelPlugin.empty())
      factory.requirePlugin(PluginKind::model, filter.modelPlugin, filter.path + "/model/plugin");
  }

  ValidationSummary summary;
  const Where modelAt{e.file, "/model"};
  // The observer's model first (errors in "parameters" point there), then the true one.
  factory.filterModel(0);
  const auto truth = factory.truthModel();
  located(e.modelTruthParameters.is_object() ? Where{e.file, "/model/truth_parameters"} : modelAt,
          "the initial state of the true model", [&] {
    Kinematics kinematics(*truth);
    return initialState(*truth, kinematics);
  });
  for (std::size_t m = 0; m < e.modelErrors.size(); ++m)
    for (int slot = 0; slot <= static_cast<int>(e.filters.size()); ++slot)
      if (slot == 0 || factory.modelSlot(slot - 1) == slot)
        validateOnModel(factory, *truth, static_cast<int>(m), slot, summary);

  // A replayed log is read and checked here too, so a bad one stops the study before any run.
  if (e.log.enabled) readReplayLog(factory, *truth, *factory.filterModel(0));

  std::set<std::pair<int, std::string>> used;
  used.insert({static_cast<int>(PluginKind::model), e.modelPlugin});
  for (const auto& set : e.sensorSets)
    for (const auto& sensor : set.sensors) used.insert({static_cast<int>(PluginKind::sensor), sensor.plugin});
  for (const auto& filter : e.filters) {
    used.insert({static_cast<int>(PluginKind::filter), filter.plugin});
    if (!filter.modelPlugin.empty()) used.insert({static_cast<int>(PluginKind::model), filter.modelPlugin});
  }
  for (const auto& plugin : PluginRegistry::instance().plugins())
    if (used.count({static_cast<int>(plugin.kind), plugin.name}))
      summary.plugins.push_back({{"kind", kindWord(plugin.kind)},
                                 {"name", plugin.name},
                                 {"version", plugin.version},
                                 {"file", plugin.file}});
  summary.runs = expandGrid(e).size();
  return summary;
}

}  // namespace mbobs::runner

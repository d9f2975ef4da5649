#include "mbobs/runner/experiment_schema.hpp"

#include <string>

#include "mbobs/parameters.hpp"

namespace mbobs::runner {
namespace {

using nlohmann::json;

json text(const char* description) { return {{"type", "string"}, {"description", description}}; }
json positive(const char* description) {
  return {{"type", "number"}, {"exclusiveMinimum", 0}, {"description", description}};
}
json object(json properties, std::vector<std::string> required = {}) {
  json out = {{"type", "object"}, {"properties", std::move(properties)}, {"additionalProperties", false}};
  if (!required.empty()) out["required"] = required;
  return out;
}
json arrayOf(json items, bool nonEmpty = true) {
  json out = {{"type", "array"}, {"items", std::move(items)}};
  if (nonEmpty) out["minItems"] = 1;
  return out;
}
json ref(PluginKind kind, const std::string& name) {
  return {{"$ref", std::string("#/definitions/") + toString(kind) + "/" + name}};
}
/// "if the entry's `plugin` is NAME then `then`", one per plugin of `kind` that declares parameters.
json perPlugin(const std::vector<PluginInfo>& plugins, PluginKind kind, const auto& then) {
  json out = json::array();
  for (const auto& p : plugins)
    if (p.kind == kind && p.parameters.count > 0)
      out.push_back({{"if", {{"properties", {{"plugin", {{"const", p.name}}}}}, {"required", {"plugin"}}}},
                     {"then", then(p)}});
  return out;
}

/// A model entry: {"plugin", "parameters", "parameters_file"} (and, at the top, "truth_parameters").
json modelEntry(const std::vector<PluginInfo>& plugins, bool truth) {
  json properties = {{"plugin", text("the model plugin's name (mbobs plugins)")},
                     {"parameters", {{"type", "object"}}},
                     {"parameters_file", text("a JSON file of the model's parameters, under \"parameters\"")}};
  if (truth) properties["truth_parameters"] = {{"type", "object"}};
  json entry = object(properties, {"plugin"});
  entry["allOf"] = perPlugin(plugins, PluginKind::model, [&](const PluginInfo& p) {
    json then = {{"properties", {{"parameters", ref(PluginKind::model, p.name)}}}};
    if (truth) then["properties"]["truth_parameters"] = ref(PluginKind::model, p.name);
    return then;
  });
  return entry;
}

/// A sensor: the runner's keys beside the plugin's parameters, in one object.
json sensorEntry(const std::vector<PluginInfo>& plugins) {
  const json own = {{"plugin", text("the sensor plugin's name (mbobs plugins)")},
                    {"std_scale", {{"description", "κ: the filters assume κ·σ (a number > 0 or one per channel)"}}},
                    {"truth_parameters", {{"type", "object"}}},
                    {"label", text("the sensor's name in columns and tables")},
                    {"log_columns", {{"type", "array"}, {"items", {{"type", json::array({"string", "null"})}}}}},
                    {"gate_chi2", positive("chi-square gate per channel, 1 degree of freedom")}};
  json entry = {{"type", "object"}, {"properties", own}, {"required", {"plugin", "attach"}}};
  entry["allOf"] = perPlugin(plugins, PluginKind::sensor, [&](const PluginInfo& p) {
    json properties = own;
    const json declared = parametersSchema(p.parameters);
    for (const auto& [key, value] : declared["properties"].items()) properties[key] = value;
    properties["truth_parameters"] = ref(PluginKind::sensor, p.name);
    properties["truth_parameters"]["description"] = "parameters of the truth-side sensor";
    return json{{"properties", properties}, {"additionalProperties", false}};
  });
  return entry;
}

json filterEntry(const std::vector<PluginInfo>& plugins) {
  json override = object({{"sensor_sets", arrayOf(text("a sensor set's name"))},
                                {"parameters", {{"type", "object"}}},
                                {"std_scale", {{"type", "object"},
                                               {"description", "κ per sensor label for this filter on these sets "
                                                               "(a number > 0 or one per channel)"}}},
                                {"note", text("why")}},
                               {"sensor_sets"});
  override["anyOf"] = json::array({json{{"required", {"parameters"}}}, json{{"required", {"std_scale"}}}});
  json entry = object({{"name", text("the filter's name in the tables (default: the plugin's)")},
                       {"plugin", text("the filter plugin's name (mbobs plugins)")},
                       {"parameters", {{"type", "object"}}},
                       {"sensor_sets", arrayOf(text("a sensor set's name"))},
                       {"overrides", arrayOf(override, false)},
                       {"model", modelEntry(plugins, false)},
                       {"note", text("free text")}},
                      {"plugin"});
  entry["allOf"] = perPlugin(plugins, PluginKind::filter, [&](const PluginInfo& p) {
    json overrideItem = json::object();
    overrideItem["properties"]["parameters"] = ref(PluginKind::filter, p.name);
    json then = json::object();
    then["properties"]["parameters"] = ref(PluginKind::filter, p.name);
    then["properties"]["overrides"]["items"] = overrideItem;
    return then;
  });
  return entry;
}

json topLevel(const std::vector<PluginInfo>& plugins) {
  const json modelError = object({{"name", text("the model error's name in the tables")},
                                  {"kinds", arrayOf(text("a model-error kind"), false)},
                                  {"scale", positive("multiplies every error")},
                                  {"note", text("free text")}},
                                 {"kinds"});
  const json sensorSet = object({{"name", text("the sensor set's name in the tables")},
                                 {"sensors", arrayOf(sensorEntry(plugins))},
                                 {"note", text("free text")}},
                                {"name", "sensors"});
  const json log = object({{"file", text("the recorded log's CSV file")},
                           {"truth", {{"type", "boolean"}}},
                           {"note", text("free text")},
                           {"time_column", text("the log's time column")},
                           {"time_origin_s", {{"type", "number"}}},
                           {"output_truth", {{"type", "object"}}},
                           {"repeated_readings", {{"enum", {"keep", "drop"}}}}},
                          {"file"});
  return object({{"name", text("the study's name")},
                 {"note", text("free text")},
                 {"model", modelEntry(plugins, true)},
                 {"model_errors", {{"anyOf", {modelError, arrayOf(modelError)}}}},
                 {"sensor_sets", arrayOf(sensorSet)},
                 {"filters", arrayOf(filterEntry(plugins))},
                 {"dt", positive("the filter step, s")},
                 {"duration", positive("the simulated time, s")},
                 {"repetitions", {{"type", "integer"}, {"minimum", 1}}},
                 {"seed", {{"type", "integer"}, {"minimum", 0}}},
                 {"timing_repetitions", {{"type", "integer"}, {"minimum", 1}}},
                 {"truth_formulation", {{"type", "string"}}},
                 {"output", object({{"plots", {{"type", "boolean"}}}, {"history_csv", {{"type", "boolean"}}}})},
                 {"log", log}},
                {"name", "model", "sensor_sets", "filters", "dt", "duration"});
}

}  // namespace

nlohmann::json experimentSchema(const std::vector<PluginInfo>& plugins) {
  json schema = topLevel(plugins);
  schema["$schema"] = "http://json-schema.org/draft-07/schema#";
  schema["title"] = "mbobs experiment (docs/experiment-format.md)";
  json definitions = {{"model", json::object()}, {"sensor", json::object()}, {"filter", json::object()}};
  for (const auto& p : plugins)
    if (p.parameters.count > 0) {
      json parameters = parametersSchema(p.parameters);
      parameters["description"] = "the parameters of the " + std::string(toString(p.kind)) + " plugin " + p.name;
      definitions[toString(p.kind)][p.name] = parameters;
    }
  schema["definitions"] = definitions;
  return schema;
}

}  // namespace mbobs::runner

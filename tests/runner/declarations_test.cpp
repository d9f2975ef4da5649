// Every plugin of the repository declares its parameters (mbobs/parameters.hpp), and the
// declaration is what the code reads: the tables are well formed, every model and sensor reads
// its defaults through them (a read the table does not declare, or another default, throws
// std::logic_error), every filter resolves to keys it declares with the declared defaults (and,
// for the noise keys, those of defaultsPerModel on the model), and an unknown key names the
// valid ones. The program's --describe and schema are tested in cli_test.cpp and
// tests/repository/schema_test.py.
#include <set>
#include <stdexcept>

#include <catch2/catch.hpp>

#include "mbobs/parameters.hpp"
#include "mbobs/registry.hpp"
#include "mbobs/runner/experiment.hpp"
#include "mbobs/runner/instantiate.hpp"
#include "support.hpp"

using namespace runner_test;
using nlohmann::json;

namespace {

const mbobs::PluginInfo* pluginNamed(const std::vector<mbobs::PluginInfo>& plugins, mbobs::PluginKind kind,
                                     const std::string& name) {
  for (const auto& p : plugins)
    if (p.kind == kind && p.name == name) return &p;
  return nullptr;
}

/// Declared default and resolved value agree (numbers to 1e-12, relative).
bool sameValue(const json& a, const json& b) {
  if (a.is_number() && b.is_number())
    return std::abs(a.get<double>() - b.get<double>()) <= 1e-12 * std::max(std::abs(a.get<double>()), 1.0);
  return a == b;
}

}  // namespace

TEST_CASE("every model, sensor and filter plugin declares its parameters in a well-formed table", "[declarations]") {
  auto& registry = mbobs::PluginRegistry::instance();
  const auto plugins = registry.plugins();
  std::set<std::string> names;
  for (const auto& p : plugins) {
    INFO(toString(p.kind) << " " << p.name);
    names.insert(p.name);
    REQUIRE(p.parameters.count > 0);
    std::set<std::string> keys;
    for (const auto& d : p.parameters) {
      INFO(d.key);
      CHECK(keys.insert(d.key).second);  // each key once
      CHECK(std::string(d.meaning).size() > 10);
      if (d.fallback[0] != '\0') {
        const json fallback = json::parse(d.fallback, nullptr, false);
        REQUIRE_FALSE(fallback.is_discarded());
        if (d.type == mbobs::ParameterType::choice) {
          const auto choices = mbobs::choicesOf(d);
          CHECK(choices.size() >= 2);
          CHECK(std::find(choices.begin(), choices.end(), fallback.get<std::string>()) != choices.end());
        }
      }
    }
  }
  for (const char* name : {"fourbar", "fivebar", "pendulum-chain", "nbar-chain", "planar", "vehicle", "single_track",
                           "gyroscope", "encoder", "angle", "velocity", "accelerometer", "imu", "gps", "body_velocity",
                           "wheel_encoder", "accelerometer_3pt", "errorEKF", "errorEKF_FE", "CEKF", "DEKF", "UKF", "SCKF",
                           "DIEKFpm", "errorEKF_EJ", "Direct_eEKF_FJ", "Direct_eEKF_FE", "AerrorEKF", "errorEKF_shaping",
                           "DEKFprojections", "CEKF_TR", "DIEKFacc", "BatchMRF", "SSUKF"})
    CHECK(names.count(name) == 1);
}

TEST_CASE("a model reads its defaults through its declarations", "[declarations]") {
  auto& registry = mbobs::PluginRegistry::instance();
  for (const auto& p : registry.plugins()) {
    if (p.kind != mbobs::PluginKind::model) continue;
    INFO(p.name);
    const json parameters = p.name == "planar"
                                ? json{{"mechanism", sourceDir() + "/configs/mechanisms/fourbar.json"}}
                                : json::object();
    CHECK_NOTHROW(registry.createModel(p.name, parameters));  // a logic_error if a read is undeclared
  }
  // An unknown key names the nearest and every valid key.
  try {
    registry.createModel("fourbar", json{{"gravity_m_s", -9.81}});
    FAIL("no error");
  } catch (const mbobs::Error& e) {
    const std::string message = e.what();
    CHECK(contains(message, "unknown key 'gravity_m_s'; did you mean 'gravity_m_s2'?"));
    CHECK(contains(message, "(valid keys: bar_lengths_m, bar_masses_kg, constant_torque_N_m,"));
  }
}

TEST_CASE("every filter resolves to the keys it declares, with the declared defaults", "[declarations]") {
  // Each filter on each shipped linkage, every parameter left to its default.
  const auto plugins = mbobs::PluginRegistry::instance().plugins();
  for (const char* model : {"fourbar", "fivebar"}) {
    json study = smallStudy();
    study["model"] = {{"plugin", model}};
    study["sensor_sets"] = json::parse(R"([{"name": "gyro", "sensors": [{"plugin": "gyroscope", "attach": "coupler"}]}])");
    if (std::string(model) == "fivebar") study["sensor_sets"][0]["sensors"][0]["attach"] = "coupler1";
    study["model_errors"] = {{"kinds", json::array()}};
    study["filters"] = json::array();
    for (const auto& p : plugins)
      if (p.kind == mbobs::PluginKind::filter) study["filters"].push_back({{"plugin", p.name}});
    const auto summary = mbobs::runner::validateObjects(mbobs::runner::parseExperiment(study, "declared.json"), false);
    REQUIRE(summary.resolvedFilters.size() == study["filters"].size());
    for (const auto& entry : summary.resolvedFilters) {
      const auto* plugin = pluginNamed(plugins, mbobs::PluginKind::filter, entry["plugin"]);
      REQUIRE(plugin != nullptr);
      REQUIRE(plugin->defaultsPerModel != nullptr);
      const json perModel = plugin->defaultsPerModel();
      const json& modelDefaults = perModel.contains(model) ? perModel[model] : perModel["*"];
      for (const auto& [key, value] : entry["parameters"].items()) {
        INFO(model << " " << plugin->name << " " << key << " = " << value.dump());
        const auto* declared = plugin->parameters.find(key);
        REQUIRE(declared != nullptr);  // resolved, so read: it must be declared
        if (declared->fallback[0] != '\0') CHECK(sameValue(json::parse(declared->fallback), value));
        if (modelDefaults.contains(key)) CHECK(sameValue(modelDefaults[key], value));
        CHECK((declared->fallback[0] != '\0' || modelDefaults.contains(key) || value.is_array() ||
               value.is_object()));
      }
    }
  }
}

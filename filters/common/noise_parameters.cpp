#include "noise_parameters.hpp"

#include "demo_tuning.hpp"
#include "dof_names.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace mbobs::filters {
namespace {
constexpr double deg(double degrees) { return degrees * std::numbers::pi / 180.0; }
}  // namespace

NoiseParameters NoiseParameters::classDefaults() {
  // Class defaults of the toolbox's mbeEstimatorFilterBase.
  NoiseParameters p;
  p.initVarZ = p.initVarZp = p.initVarZpp = deg(5) * deg(5);
  p.transitionNoiseZ = deg(1) * deg(1);
  p.transitionNoiseZp = deg(50) * deg(50);
  p.transitionNoiseZpp = deg(100) * deg(100);
  return p;
}

NoiseParameters NoiseParameters::defaultsFor(const std::string& filter, const Model& model) {
  return DemoTuning::shipped().defaultsFor(filter, model.name());
}

namespace {
// The keys, with the scalar they set.
struct KeyField {
  const char* key;
  double NoiseParameters::*field;
};
constexpr KeyField keyFields[] = {{"init_var_z", &NoiseParameters::initVarZ},
                                  {"init_var_zp", &NoiseParameters::initVarZp},
                                  {"init_var_zpp", &NoiseParameters::initVarZpp},
                                  {"transition_noise_z", &NoiseParameters::transitionNoiseZ},
                                  {"transition_noise_zp", &NoiseParameters::transitionNoiseZp},
                                  {"transition_noise_zpp", &NoiseParameters::transitionNoiseZpp}};

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

double nonNegative(const nlohmann::json& value, const std::string& location) {
  if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0.0)
    throw InputError(location + ": expected a non-negative number, got " + value.dump());
  return value.get<double>();
}
}  // namespace

NoiseParameters NoiseParameters::read(JsonReader& r, const NoiseParameters& d,
                                      const std::vector<std::string>& perDofKeys) {
  NoiseParameters p = d;
  p.perDof.clear();
  for (const auto& kf : keyFields) {
    const std::string key = kf.key;
    const bool objectAllowed = std::find(perDofKeys.begin(), perDofKeys.end(), key) != perDofKeys.end();
    if (!r.has(key) || !r.value(key).is_object() || !objectAllowed) {
      if (r.has(key) && r.value(key).is_object())
        throw InputError(r.locationOf(key) + ": expected a non-negative number" +
                         (perDofKeys.empty() ? std::string(" (this filter takes no per-DOF values)")
                                             : " (per-DOF values {\"<DOF>\": value} are accepted for " +
                                                   joined(perDofKeys) + ")"));
      p.*kf.field = r.nonNegativeNumber(key, d.*kf.field);
      continue;
    }
    PerDof entry{key, r.locationOf(key), {}};
    for (auto it = r.value(key).begin(); it != r.value(key).end(); ++it) {
      const double value = nonNegative(it.value(), entry.location + "/" + it.key());
      if (it.key() == "default")
        p.*kf.field = value;
      else
        entry.values.emplace_back(it.key(), value);
    }
    p.perDof.push_back(std::move(entry));
  }
  return p;
}

Eigen::VectorXd NoiseParameters::forDofs(const std::string& key, const Model& model) const {
  const KeyField* kf = nullptr;
  for (const auto& candidate : keyFields)
    if (key == candidate.key) kf = &candidate;
  if (kf == nullptr) throw std::logic_error("NoiseParameters::forDofs: unknown key " + key);
  const auto& independent = model.independentIndices();
  Eigen::VectorXd out = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(independent.size()), this->*kf->field);
  for (const auto& entry : perDof) {
    if (entry.key != key) continue;
    for (const auto& [name, value] : entry.values)
      out[dofPosition(model, name, entry.location + "/" + name, "\"default\" for the DOFs not named")] = value;
  }
  return out;
}

const std::vector<std::string>& NoiseParameters::dofStateKeys() {
  static const std::vector<std::string> keys{"init_var_z", "init_var_zp", "transition_noise_zp", "transition_noise_zpp"};
  return keys;
}

NoiseParameters::DofState NoiseParameters::dofState(const Model& model) const {
  return {forDofs("init_var_z", model), forDofs("init_var_zp", model), forDofs("transition_noise_zp", model),
          forDofs("transition_noise_zpp", model)};
}

std::vector<TunableParameter> NoiseParameters::tunable(const std::vector<std::string>& keys) {
  std::vector<TunableParameter> out;
  for (const auto& key : keys) {
    if (std::none_of(std::begin(keyFields), std::end(keyFields), [&](const KeyField& kf) { return key == kf.key; }))
      throw std::logic_error("NoiseParameters::tunable: unknown key " + key);
    const bool variance = key.rfind("init_var_", 0) == 0;
    out.push_back({key, variance ? 1e-8 : 1e-6, variance ? 10.0 : 1e4});
  }
  return out;
}

void NoiseParameters::writeTo(nlohmann::json& out) const {
  for (const auto& kf : keyFields) out[kf.key] = this->*kf.field;
  for (const auto& entry : perDof) {
    nlohmann::json object = nlohmann::json::object();
    object["default"] = out[entry.key];
    for (const auto& [name, value] : entry.values) object[name] = value;
    out[entry.key] = object;
  }
}

}  // namespace mbobs::filters

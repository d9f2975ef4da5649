#include "full_state_options.hpp"

#include "choice.hpp"
#include "mbobs/json_reader.hpp"

namespace mbobs::filters {
namespace {
const Names<bool> kDependentNoise{{"diagonal", false}, {"tangent", true}};
}  // namespace

FullStateOptions FullStateOptions::read(const nlohmann::json& parameters, const std::string& location,
                                        const NoiseParameters& noiseDefaults, const Keys& keys) {
  JsonReader reader(parameters, location);
  reader.declare(keys.declared);
  FullStateOptions o;
  o.noise = NoiseParameters::read(reader, noiseDefaults);
  const std::string dependentNoise = reader.string("dependent_noise", "diagonal");
  o.dependentNoise.variance = reader.nonNegativeNumber("dependent_noise_variance", o.dependentNoise.variance);
  o.constraintTolerance = reader.positiveNumber("constraint_tolerance", o.constraintTolerance);
  o.maxIterations = reader.integer(keys.iterations, keys.iterationsDefault);
  o.constraintNoise = reader.positiveNumber(keys.constraintNoise, keys.constraintNoiseDefault);
  o.constraintNoiseDecay = reader.nonNegativeNumber(keys.decay, keys.decayDefault);
  reader.finish();
  o.dependentNoise.tangent = chosen(reader, "dependent_noise", dependentNoise, kDependentNoise);
  if (o.maxIterations < 1)
    throw InputError(reader.locationOf(keys.iterations) + ": expected an integer ≥ 1, got " +
                     std::to_string(o.maxIterations));
  return o;
}

nlohmann::json FullStateOptions::resolved(const Keys& keys) const {
  nlohmann::json out = nlohmann::json::object();
  noise.writeTo(out);
  out["dependent_noise"] = nameOf(dependentNoise.tangent, kDependentNoise);
  out["dependent_noise_variance"] = dependentNoise.variance;
  out["constraint_tolerance"] = constraintTolerance;
  out[keys.iterations] = maxIterations;
  out[keys.constraintNoise] = constraintNoise;
  out[keys.decay] = constraintNoiseDecay;
  return out;
}

}  // namespace mbobs::filters

namespace mbobs::filters {

std::vector<TunableParameter> FullStateOptions::tunable() {
  auto out = NoiseParameters::tunable({"init_var_z", "init_var_zp", "transition_noise_zp", "transition_noise_zpp"});
  out.push_back({"dependent_noise_variance", 1e-6, 10.0});
  return out;
}

}  // namespace mbobs::filters

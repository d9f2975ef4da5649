#include "ukf.hpp"

#include <string>

#include "mbobs/json_reader.hpp"
#include "ukf_parameters.hpp"

namespace mbobs::filters {

UkfOptions UkfOptions::read(const nlohmann::json& parameters, const std::string& location,
                            const NoiseParameters& noiseDefaults, const Model& model) {
  JsonReader reader(parameters, location);
  reader.declare(kUkfParameters);
  UkfOptions o;
  o.common = SigmaPointOptions::read(reader, noiseDefaults);
  o.alpha = reader.positiveNumber("alpha", o.alpha);
  o.beta = reader.number("beta", o.beta);
  o.kappa = reader.number("kappa", o.kappa);
  reader.finish();
  o.common.check(reader);
  const int L = 2 * static_cast<int>(o.common.estimatedDofs(model).size());
  if (!(o.alpha * o.alpha * (L + o.kappa) > 0.0))
    throw InputError(reader.locationOf("kappa") + ": alpha²·(L + kappa) must be positive (L = " +
                     std::to_string(L) + "), got kappa = " + std::to_string(o.kappa));
  return o;
}

nlohmann::json UkfOptions::resolved() const {
  nlohmann::json out = nlohmann::json::object();
  common.writeTo(out);
  out["alpha"] = alpha;
  out["beta"] = beta;
  out["kappa"] = kappa;
  return out;
}

SigmaPointFilter::Configuration Ukf::configure(const FilterSetup& setup) {
  const auto options =
      UkfOptions::read(setup.parameters, parametersLocation(), NoiseParameters::defaultsFor(name(), *model_), *model_);
  const int L = 2 * static_cast<int>(options.common.estimatedDofs(*model_).size());
  Configuration c;
  c.options = options.common;
  c.set = std::make_unique<SymmetricSigmaPoints>(L, options.alpha, options.beta, options.kappa);
  c.resolved = options.resolved();
  return c;
}

}  // namespace mbobs::filters

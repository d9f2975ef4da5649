#include "ssukf.hpp"

#include <string>

#include "mbobs/json_reader.hpp"
#include "ssukf_parameters.hpp"

namespace mbobs::filters {

SsukfOptions SsukfOptions::read(const nlohmann::json& parameters, const std::string& location,
                                const NoiseParameters& noiseDefaults) {
  JsonReader reader(parameters, location);
  reader.declare(kSsukfParameters);
  SsukfOptions o;
  o.common = SigmaPointOptions::read(reader, noiseDefaults);
  o.alpha = reader.positiveNumber("alpha", o.alpha);
  o.beta = reader.number("beta", o.beta);
  o.centralWeight = reader.nonNegativeNumber("central_weight", o.centralWeight);
  o.threads = reader.integer("threads", o.threads);
  reader.finish();
  o.common.check(reader);
  if (!(o.centralWeight < 1.0))
    throw InputError(reader.locationOf("central_weight") + ": expected a number in [0, 1), got " +
                     std::to_string(o.centralWeight));
  if (o.threads < 1 || o.threads > kMaxThreads)
    throw InputError(reader.locationOf("threads") + ": expected 1 to " + std::to_string(kMaxThreads) + ", got " +
                     std::to_string(o.threads));
  return o;
}

nlohmann::json SsukfOptions::resolved() const {
  nlohmann::json out = nlohmann::json::object();
  common.writeTo(out);
  out["alpha"] = alpha;
  out["beta"] = beta;
  out["central_weight"] = centralWeight;
  out["threads"] = threads;
  return out;
}

SigmaPointFilter::Configuration Ssukf::configure(const FilterSetup& setup) {
  const auto options =
      SsukfOptions::read(setup.parameters, parametersLocation(), NoiseParameters::defaultsFor(name(), *model_));
  const int L = 2 * static_cast<int>(options.common.estimatedDofs(*model_).size());
  Configuration c;
  c.options = options.common;
  c.set = std::make_unique<SphericalSimplexSigmaPoints>(L, options.alpha, options.beta, options.centralWeight);
  c.resolved = options.resolved();
  c.workspacePerPoint = true;
  c.threads = options.threads;
  return c;
}

}  // namespace mbobs::filters

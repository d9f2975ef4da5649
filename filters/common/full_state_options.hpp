#pragma once
/// The options of the filters on the full state [q; q̇] (SCKF, DIEKFpm), read, checked and written
/// back in one place: the NoiseParameters keys, "dependent_noise" ("diagonal" | "tangent"),
/// "dependent_noise_variance" (≥ 0, 1), "constraint_tolerance" (> 0, 1e-3, on ‖[Φ; Φq q̇]‖₂) and
/// three keys each filter names its own way (Keys): its iteration limit (an integer ≥ 1), the
/// noise of its constraint measurements (> 0) and that noise's decay per iteration (≥ 0).
#include <nlohmann/json.hpp>

#include "full_state_noise.hpp"
#include "mbobs/parameters.hpp"
#include "noise_parameters.hpp"

namespace mbobs::filters {

struct FullStateOptions {
  /// The names and defaults of the three keys of one filter.
  struct Keys {
    const char* iterations;
    int iterationsDefault;
    const char* constraintNoise;
    double constraintNoiseDefault;
    const char* decay;
    double decayDefault;
    ParameterList declared;  ///< the filter's declarations of all its keys (parameters.hpp)
  };

  NoiseParameters noise;
  DependentNoiseOptions dependentNoise;
  double constraintTolerance = 1e-3;
  int maxIterations = 1;
  double constraintNoise = 0.0;       ///< SCKF: α of ξ = α·D P Dᵀ; DIEKFpm: the variance p
  double constraintNoiseDecay = 0.0;  ///< SCKF: β of ξ ← e^(−β)·ξ; DIEKFpm: d of p·e^(−d·k)

  /// Throws InputError naming `location` and the key (unknown keys first, then the values).
  static FullStateOptions read(const nlohmann::json& parameters, const std::string& location,
                               const NoiseParameters& noiseDefaults, const Keys& keys);
  nlohmann::json resolved(const Keys& keys) const;
  /// What `mbobs tune` may search: the noise keys the full-state prediction reads and
  /// dependent_noise_variance in [1e-6, 10].
  static std::vector<TunableParameter> tunable();
};

}  // namespace mbobs::filters

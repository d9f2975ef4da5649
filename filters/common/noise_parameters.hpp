#pragma once
/// The noise parameters every filter of the reference study reads (mbeEstimatorFilterBase), under
/// the reference's names so numbers can be compared: initial variances of z, ż, z̈ and the
/// "transition noise" of z, ż, z̈. Each filter documents how it turns them into a plant-noise
/// matrix (continuous PSD, Van Loan, per-step variance). Defaults per mechanism and filter come
/// from the tuning table (demo_tuning.hpp: the values of the reference toolbox's demo); a model
/// without an entry gets the class defaults.
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "mbobs/json_reader.hpp"
#include "mbobs/filter.hpp"
#include "mbobs/model.hpp"
#include "mbobs/plant_noise.hpp"  // vanLoanPlantNoise, which the DOF-state filters build from these

namespace mbobs::filters {

struct NoiseParameters {
  /// The value of every DOF (or, with per-DOF values, of every DOF not named).
  double initVarZ = 0, initVarZp = 0, initVarZpp = 0;
  double transitionNoiseZ = 0, transitionNoiseZp = 0, transitionNoiseZpp = 0;

  /// Values given per DOF: a key written as an object {"<DOF name>": value, ...,
  /// "default": value for the DOFs not named (optional)}. DOF names are the model's
  /// independent coordinates (Model::coordinateNames at independentIndices()).
  struct PerDof {
    std::string key;       ///< "init_var_z", ...
    std::string location;  ///< the reader's location of the key, for messages
    std::vector<std::pair<std::string, double>> values;
  };
  std::vector<PerDof> perDof;

  /// The reference's class defaults: init_var_* = deg(5)², transition_noise_z =
  /// deg(1)², transition_noise_zp = deg(50)², transition_noise_zpp = deg(100)².
  static NoiseParameters classDefaults();
  /// The defaults of the filter called `filter` (Filter::name()) on `model`: the shipped tuning
  /// table's entry for model.name(), the model's tuning key (DemoTuning::shipped()).
  static NoiseParameters defaultsFor(const std::string& filter, const Model& model);
  /// Reads "init_var_z", "init_var_zp", "init_var_zpp", "transition_noise_z",
  /// "transition_noise_zp", "transition_noise_zpp" (all ≥ 0), keeping `defaults` for the rest.
  /// With `perDofKeys`, those keys may also be objects keyed by DOF name (see PerDof); any
  /// other key given as an object is refused, naming the keys that accept one.
  static NoiseParameters read(JsonReader& reader, const NoiseParameters& defaults,
                              const std::vector<std::string>& perDofKeys = {});
  /// The value of `key` for each DOF of `model` (size dofCount(), independentIndices() order).
  /// Throws InputError ("<location>/<name>: ... is not a DOF of model ...; DOFs: ...") for a
  /// name that is not one of the model's DOFs.
  Eigen::VectorXd forDofs(const std::string& key, const Model& model) const;
  /// The keys that filters with the state [z; ż] of the DOFs (errorEKF, DEKF, UKF) take per DOF.
  static const std::vector<std::string>& dofStateKeys();
  /// Their values per DOF (size dofCount()): P0 = diag(initVarZ, initVarZp), Van Loan PSDs qa, qb.
  struct DofState {
    Eigen::VectorXd initVarZ, initVarZp, qa, qb;
  };
  DofState dofState(const Model& model) const;
  /// `keys` as parameters `mbobs tune` may search, with their bounds (log scale): initial
  /// variances init_var_* in [1e-8, 10] (squared units of the coordinates), PSDs
  /// transition_noise_* in [1e-6, 1e4]; wide enough to hold every tuning the studies use.
  static std::vector<TunableParameter> tunable(const std::vector<std::string>& keys);
  /// Scalars as numbers; per-DOF keys as objects (with "default"), so the result reads back.
  void writeTo(nlohmann::json& out) const;
};

}  // namespace mbobs::filters

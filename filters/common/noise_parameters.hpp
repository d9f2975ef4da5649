#pragma once
/// The noise parameters every filter of the reference study reads (spec §6.0), under the
/// reference's names so numbers can be compared: initial variances of z, ż, z̈ and the
/// "transition noise" of z, ż, z̈. Each filter documents how it turns them into a plant-noise
/// matrix (continuous PSD, Van Loan, per-step variance). Defaults per mechanism and filter are
/// the reference demo's (spec §6.16); any other model gets the class defaults.
#include <string>

#include <Eigen/Core>

#include "mbobs/json_reader.hpp"

namespace mbobs::filters {

struct NoiseParameters {
  double initVarZ, initVarZp, initVarZpp;
  double transitionNoiseZ, transitionNoiseZp, transitionNoiseZpp;

  /// Defaults of spec §6.16 for `filter` ("errorEKF", "CEKF", ...) on `model` ("fourbar", ...).
  static NoiseParameters defaultsFor(const std::string& filter, const std::string& model);
  /// Reads "init_var_z", "init_var_zp", "init_var_zpp", "transition_noise_z",
  /// "transition_noise_zp", "transition_noise_zpp" (all ≥ 0), keeping `defaults` for the rest.
  static NoiseParameters read(JsonReader& reader, const NoiseParameters& defaults);
  void writeTo(nlohmann::json& out) const;
};

/// Van Loan discretisation of a double integrator driven by white noise of PSD qa on ż and qb
/// on z̈ (spec §6.0), for f DOFs in the layout [z; ż]:
///   [ (qa·dt + qb·dt³/3)·I   qb·dt²/2·I ]
///   [  qb·dt²/2·I            qb·dt·I    ]
Eigen::MatrixXd vanLoanPlantNoise(int dofs, double qa, double qb, double dt);

}  // namespace mbobs::filters

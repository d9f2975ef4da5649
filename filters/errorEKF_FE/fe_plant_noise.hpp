#pragma once
/// errorEKF_FE's model of the plant noise on its error state [δz; δż; δz̈] (3f), the strategy its
/// variants replace: white (errorEKF_FE: Q_d = diag(0, 0, transition_noise_zpp·I) a step, the
/// toolbox's mbeEstimatorIncrManifold_ace_full_jac), re-estimated from the corrections
/// (AerrorEKF), or coloured by a noise state appended to the error state (errorEKF_shaping).
/// Chosen once, by the plugin; the filter calls it at every step. No allocation after initialize().
#include <string>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "mbobs/json_reader.hpp"
#include "mbobs/model.hpp"
#include "mbobs/parameters.hpp"

namespace mbobs::filters {

class FePlantNoise {
public:
  virtual ~FePlantNoise();
  /// Reads its own keys from the filter's parameters (before the reader's finish()), for the
  /// filter called `filter` on `model` (tuning-table defaults by model.name()).
  virtual void read(JsonReader& reader, const Model& model, const std::string& filter) = 0;
  /// The filter's whole parameter table with this model's keys (errorEKF_FE's plus its own).
  virtual ParameterList parameters() const = 0;
  /// Its keys with the values in force.
  virtual void writeTo(nlohmann::json& out) const = 0;
  /// Entries it appends to the error state (0, or 3f for a noise state).
  virtual int extraStates(int dofs) const = 0;
  /// P is (3f + extraStates)², its [δz; δż; δz̈] block P0 already set: sets the rest and its own
  /// state. transitionNoiseZpp: the per-step variance of δz̈ (rad²/s⁴ or the DOF's units).
  virtual void initialize(int dofs, double transitionNoiseZpp, Eigen::MatrixXd& P) = 0;
  /// P ← F_a P F_aᵀ + Q_a, F (3f×3f) this step's transition, `scratch` sized as P; the prior δX⁻
  /// into `prior` (sized as P's side). Returns false if the prior is zero (and leaves it unset).
  virtual bool predict(const Eigen::MatrixXd& F, Eigen::MatrixXd& P, Eigen::VectorXd& prior,
                       Eigen::MatrixXd& scratch) = 0;
  /// After the update: δX⁺ (the whole state), P⁺, this step's F; `updated`: readings applied.
  virtual void corrected(const Eigen::VectorXd& posterior, const Eigen::MatrixXd& P, const Eigen::MatrixXd& F,
                         bool updated) = 0;
};

/// errorEKF_FE's own: Q_d = diag(0, 0, transition_noise_zpp·I_f) a step, no keys of its own.
class WhitePlantNoise final : public FePlantNoise {
public:
  void read(JsonReader&, const Model&, const std::string&) override {}
  ParameterList parameters() const override;
  void writeTo(nlohmann::json&) const override {}
  int extraStates(int) const override { return 0; }
  void initialize(int dofs, double transitionNoiseZpp, Eigen::MatrixXd& P) override;
  bool predict(const Eigen::MatrixXd& F, Eigen::MatrixXd& P, Eigen::VectorXd& prior,
               Eigen::MatrixXd& scratch) override;
  void corrected(const Eigen::VectorXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&, bool) override {}

private:
  Eigen::MatrixXd Qd_;
};

}  // namespace mbobs::filters

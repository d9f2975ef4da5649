#pragma once
/// AerrorEKF's plant noise (the toolbox's mbeEstimatorIncrManifold_AerrorEKF; covariance
/// matching, Mohamed & Schwarz, J. Geodesy 73 (1999)): errorEKF_FE's Q_d = diag(0, 0, q·I_f),
/// q per DOF re-estimated after every update with readings from the correction δX⁺ and P⁺.
/// "adaptation_form": "textbook" (default): over the k steps since the previous update, with Φ
/// the product of their transitions and P⁺_prev that update's covariance,
///   Q̂_j = (δX⁺δX⁺ᵀ + P⁺ − Φ P⁺_prev Φᵀ) / k,
/// since P⁻ = Φ P⁺_prev Φᵀ plus k steps of noise on δz̈ (the δz̈ rows of every F are [0 0 I]) |
/// "reference" (the toolbox, toolbox behaviour #19 of docs/filters.md): F of the previous update
/// for Φ and no division by k. The two are the same with a reading at every step. j ≥ 1 (the
/// first update only stores P⁺); q = |mean of the δz̈ diagonal of the last "adaptation_window"
/// (default 50) Q̂_j| (of the j there are while j is smaller). The initial q is
/// transition_noise_zpp.
#include <string>

#include <Eigen/Core>

#include "fe_plant_noise.hpp"

namespace mbobs::filters {

class AdaptivePlantNoise final : public FePlantNoise {
public:
  void read(JsonReader& reader, const Model& model, const std::string& filter) override;
  ParameterList parameters() const override;
  void writeTo(nlohmann::json& out) const override;
  int extraStates(int) const override { return 0; }
  void initialize(int dofs, double transitionNoiseZpp, Eigen::MatrixXd& P) override;
  bool predict(const Eigen::MatrixXd& F, Eigen::MatrixXd& P, Eigen::VectorXd& prior,
               Eigen::MatrixXd& scratch) override;
  void corrected(const Eigen::VectorXd& posterior, const Eigen::MatrixXd& P, const Eigen::MatrixXd& F,
                 bool updated) override;

  /// The plant noise in force: q per DOF (f), the per-step variance of δz̈.
  Eigen::VectorXd accelerationNoise() const { return Qd_.diagonal().tail(f_); }

private:
  int window_ = 50;
  bool reference_ = false;  ///< "adaptation_form": "reference"
  int f_ = 0;
  long updates_ = 0;    // updates with readings so far (j)
  int stepsSinceUpdate_ = 0;  // k
  int stored_ = 0, next_ = 0;  // estimates in the window, and where the next one goes
  Eigen::MatrixXd Qd_, estimates_, previousP_, previousF_, span_, product_;
  Eigen::VectorXd column_;
};

}  // namespace mbobs::filters

#pragma once
/// errorEKF_shaping's plant noise (the toolbox's mbeEstimatorIncrManifold_errorEKF_shaping): a
/// coloured noise state w (3f, the layout of [δz; δż; δz̈]) appended to errorEKF_FE's error
/// state, a first-order shaping filter w' = W w + white noise of covariance W_σ:
///   F_a = [F I; 0 W],  Q_a = blkdiag(0, W_σ),  W_σ = diag(0, 0, σ_zpp),  P0_w = init_var_w·I,
/// so the prior is δX⁻ = w, w⁻ = W w (not zero) and errorEKF_FE's own white noise does not enter
/// (transition_noise_zpp is unused). H_a = [H 0]; the update is X⁺ = X⁻ + K(y − h(x_MB)), as the
/// toolbox; w keeps its part of X⁺. W = diag of the per-DOF weights W1 (initially 0), adapted at
/// every step k > 2 from the lag-1 autocorrelation r1 of the estimated δz̈ over the last
/// "autocorrelation_window" (default 250) steps: W1 += r1 / min(k, window), clipped to [0, 1].
/// Keys: "shaping_noise_zpp" (σ_zpp per DOF: a number, or an object keyed by DOF name with an
/// optional "default"; the class default 1, the demo's per mechanism in configs/tuning),
/// "init_var_w" (0.001), "autocorrelation_window", "noise_state_layout" ("by_dof": entry e of w
/// weighted by its DOF's W1 | "reference": by W1 of e / 3, the toolbox's blocks of three, which
/// match the layout only for f = 1; toolbox behaviour of docs/filters.md).
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "fe_plant_noise.hpp"

namespace mbobs::filters {

struct ShapingOptions {
  Eigen::VectorXd noiseZpp;  ///< σ_zpp per DOF (f); empty: 1 for every DOF
  std::vector<std::pair<std::string, double>> noiseZppGiven;  ///< as given, for resolved()
  double initVarW = 0.001;
  int window = 250;
  bool referenceLayout = false;
  /// Reads the keys over `defaults`; throws InputError naming the reader's location and the key.
  static ShapingOptions read(JsonReader& reader, const Model& model, const ShapingOptions& defaults);
};

class ShapedPlantNoise final : public FePlantNoise {
public:
  void read(JsonReader& reader, const Model& model, const std::string& filter) override;
  ParameterList parameters() const override;
  void writeTo(nlohmann::json& out) const override;
  int extraStates(int dofs) const override { return 3 * dofs; }
  void initialize(int dofs, double transitionNoiseZpp, Eigen::MatrixXd& P) override;
  bool predict(const Eigen::MatrixXd& F, Eigen::MatrixXd& P, Eigen::VectorXd& prior,
               Eigen::MatrixXd& scratch) override;
  void corrected(const Eigen::VectorXd& posterior, const Eigen::MatrixXd& P, const Eigen::MatrixXd& F,
                 bool updated) override;

  const Eigen::VectorXd& weights() const { return W1_; }     ///< W1 per DOF (f)
  const Eigen::VectorXd& noiseState() const { return w_; }  ///< w (3f)

private:
  double lagOneAutocorrelation(int dof) const;

  ShapingOptions options_;
  int f_ = 0;
  long steps_ = 0;
  int stored_ = 0, next_ = 0;
  std::vector<int> weightOf_;  // the DOF whose W1 weights entry e of w
  Eigen::MatrixXd Fa_, Qa_, samples_;
  Eigen::VectorXd w_, W1_;
};

}  // namespace mbobs::filters

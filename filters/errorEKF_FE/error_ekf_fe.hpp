#pragma once
/// errorEKF_FE: errorEKF with force estimation (mbeEstimatorIncrManifold_ace_full_jac;
/// Sanjurjo, Dopico, Luaces, Naya, MSSP, doi:10.1016/j.ymssp.2017.12.041).
/// The error state [δz; δż; δz̈] (3f) models the acceleration error as a random walk; each
/// correction δz̈ is turned into a generalized force M̄·δz̈ (M̄ = RᵀMR) accumulated at the DOFs of
/// the filter's model (the stepper's extra force Qm), so it keeps acting in every later step. The
/// transition matrix uses the exact matrix-R derivatives ∂z̈/∂z, ∂z̈/∂ż (the toolbox's
/// eval_dzpp_dposvel) at the previous estimate:
///   F = [I + Δt²/2·A_z, Δt·I + Δt²/2·A_ż, Δt²/2·I; Δt·A_z, I + Δt·A_ż, Δt·I; 0, 0, I],
/// plant noise diag(0, 0, transition_noise_zpp) per step. Parameters as errorEKF (init_var_z,
/// init_var_zp, init_var_zpp, transition_noise_zpp, "formulation", "correction"). On a model with
/// a configuration-dependent mass matrix (a vehicle) M̄ = RᵀM(q)R is evaluated at every corrected
/// q, so the force estimate enters through the same generalized-force path, and the transition's
/// derivatives include ∂M/∂q (DynamicDerivatives).
/// Its variants (their plugins' folders) replace the plant noise (fe_plant_noise.hpp: AerrorEKF,
/// errorEKF_shaping) or keep the absolute state [z; ż; z̈] (Direct_eEKF_FE, absolute_state.hpp).
#include <functional>
#include <memory>

#include "fe_plant_noise.hpp"
#include "kalman_update.hpp"
#include "mbobs/dynamic_derivatives.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/filter_base.hpp"
#include "mbobs/kinematic_derivatives.hpp"
#include "noise_parameters.hpp"

namespace mbobs::filters {

/// errorEKF_FE's options: defaults, strict reading, written back for the manifest.
struct ErrorEkfFeOptions {
  NoiseParameters noise;
  std::string formulation = "ali3p";       ///< "formulation": "ali3p" | "matrixr"
  bool positionProblemCorrection = false;  ///< "correction": "position_problem" (else "first_order")
  /// Throws InputError naming `location` and the key. `variantKeys` reads a variant's own keys
  /// from the same reader, before unknown keys are refused; `declaration` is the whole table read
  /// against (FePlantNoise::parameters()).
  static ErrorEkfFeOptions read(const nlohmann::json& parameters, const std::string& location,
                                const NoiseParameters& noiseDefaults,
                                const std::function<void(JsonReader&)>& variantKeys,
                                ParameterList declaration);
  nlohmann::json resolved() const;
};

class ErrorEkfFe final : public FilterBase {
public:
  /// errorEKF_FE; a variant gives its name, whether it keeps the absolute state (then with the
  /// white plant noise only) and its plant-noise model (null: white).
  explicit ErrorEkfFe(std::string name = "errorEKF_FE", bool absoluteState = false,
                      std::unique_ptr<FePlantNoise> plantNoise = nullptr);
  std::string name() const override { return name_; }
  /// The noise keys this filter reads (mbobs tune).
  std::vector<TunableParameter> tunableParameters() const override { return NoiseParameters::tunable({"init_var_z", "init_var_zp", "init_var_zpp", "transition_noise_zpp"}); }
  void initialize(const FilterSetup& setup) override;
  void step(const Measurement& measurement) override;
  Eigen::VectorXd lastInnovation() const override { return update_->appliedInnovation(); }
  double lastNis() const override { return update_->nis(); }
  /// The accumulated generalized force at the DOFs (f), in the DOFs' force units.
  Eigen::VectorXd forceEstimate() const;
  /// The transition F (3f×3f) of the last step.
  const Eigen::MatrixXd& transition() const { return F_; }
  const FePlantNoise& plantNoise() const { return *plantNoise_; }

private:
  void sizeWorkspaces(const FilterSetup& setup, const NoiseParameters& noise);
  // Step phases: the transition at the previous estimate and the multibody step; the update;
  // the correction of the simulation and of the accumulated force.
  void predict();
  int updateWithReadings(const Measurement& measurement);  // the channels applied
  void correct(const Measurement& measurement);
  // The state the update keeps: the error (δx = Kν) or the absolute X (the direct twin).
  using KeepState = void (ErrorEkfFe::*)();
  KeepState keepState_ = nullptr;
  void keepErrorState() {}
  void keepAbsoluteState();

  std::string name_;
  bool absoluteState_ = false;
  std::unique_ptr<FePlantNoise> plantNoise_;
  bool positionProblemCorrection_ = false;
  bool constantMass_ = true;  // else M is evaluated at every correction
  bool hasPrior_ = false;  // this step's prior δX⁻ is non-zero (a noise state)
  std::unique_ptr<TimeStepper> stepper_;
  std::unique_ptr<KinematicDerivatives> derivatives_;
  std::unique_ptr<DynamicDerivatives> dynamics_;
  std::unique_ptr<Kinematics> kinematics_;
  std::unique_ptr<KalmanUpdate> update_;
  Eigen::MatrixXd F_, F0_, H_, hq_, hqp_, hqpp_, scratch_, M_, MR_, reducedMass_;
  Eigen::VectorXd variance_, predicted_, innovation_, dx_, prior_, absolutePrior_, absolutePosterior_, zp_, zpp_, dq_,
      force_;
};

}  // namespace mbobs::filters

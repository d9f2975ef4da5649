#pragma once
/// errorEKF: the indirect (error-state) EKF on the constraint manifold (spec §6.7; Sanjurjo et
/// al., "Accuracy and efficiency comparison of various nonlinear Kalman filters applied to
/// multibody models", Nonlinear Dyn. 88 (2017); Rodríguez et al., MSSP 2018).
///
/// A plain multibody simulation of the filter's model (ALI3-P by default) predicts the state;
/// a linear KF on the errors [δz; δż] (2f) with F = [I Δt·I; 0 I] and Van Loan plant noise
/// estimates the error from the readings; the simulation is corrected on the manifold and the
/// error reset to zero. Parameters (JSON): the NoiseParameters keys (init_var_z, init_var_zp,
/// transition_noise_zp, transition_noise_zpp are used), "formulation" ("ali3p" | "matrixr"),
/// "correction" ("first_order": q += R δz as the reference | "position_problem": z += δz then
/// the position problem, for large corrections such as GPS fixes).
#include <memory>

#include "kalman_update.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/filter.hpp"
#include "mbobs/kinematic_derivatives.hpp"
#include "noise_parameters.hpp"

namespace mbobs::filters {

class ErrorEkf final : public Filter {
public:
  std::string name() const override { return "errorEKF"; }
  void initialize(const FilterSetup& setup) override;
  void step(const Measurement& measurement) override;
  const State& estimate() const override { return state_; }
  const Eigen::MatrixXd& covariance() const override { return P_; }
  CovarianceLayout layout() const override;
  nlohmann::json resolvedParameters() const override { return resolved_; }
  FilterHealth health() const override { return health_; }
  Eigen::VectorXd lastInnovation() const override { return update_->appliedInnovation(); }

private:
  const Model* model_ = nullptr;
  const SensorSet* sensors_ = nullptr;
  double dt_ = 0.0;
  bool positionProblemCorrection_ = false;
  nlohmann::json resolved_;
  State state_;
  std::unique_ptr<TimeStepper> stepper_;
  std::unique_ptr<KinematicDerivatives> derivatives_;
  std::unique_ptr<Kinematics> kinematics_;
  std::unique_ptr<KalmanUpdate> update_;
  Eigen::MatrixXd P_, F_, Qd_, H_, hzpp_, hq_, hqp_, hqpp_, scratch_;
  Eigen::VectorXd variance_, predicted_, innovation_, dx_, zp_, dq_;
  FilterHealth health_;
};

}  // namespace mbobs::filters

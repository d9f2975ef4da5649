#pragma once
/// The reference estimation protocol (Sanjurjo et al., Nonlinear Dynamics 2017; the toolbox's
/// demo_run_observer_offline.m): a ground truth simulated with the exact model, the filter's
/// ("bad") model with deliberate errors, noisy multirate readings from the truth, a filter run.
#include <cstdint>
#include <functional>
#include <memory>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mbobs/filter.hpp"
#include "mbobs/model.hpp"
#include "mbobs/sensor_set.hpp"
#include "mbobs/simulation.hpp"

namespace mbobs {

/// Truth and uncorrected-model trajectories, by default matrix R + trapezoidal (the toolbox's
/// mbeMechTypeSimulated). Row 0 is t = 0, row i is t = i·Δt.
struct GroundTruth {
  Trajectory truth;
  Trajectory uncorrected;
  double dt = 0.0;
  Eigen::Index steps() const { return static_cast<Eigen::Index>(truth.size()) - 1; }
};
/// `formulation`: "matrixr" (the reference protocol) or any name of makeFormulation; "ali3p"
/// here starts from the initial accelerations (Ali3pOptions::startFromGivenAcceleration), since
/// a ground truth should be as accurate as the integrator allows. Throws InputError otherwise.
MBOBS_VISIBLE GroundTruth simulateGroundTruth(const Model& truthModel, const Model& filterModel,
                                              double duration, double dt,
                                              const std::string& formulation = "matrixr");
/// One model's trajectory as simulateGroundTruth makes it: from its initial state, by the
/// stepper of `formulation` (for the truth alone, or a filter model against a recorded log).
MBOBS_VISIBLE Trajectory simulateAsGroundTruth(const Model& model, double duration, double dt,
                                              const std::string& formulation = "matrixr");
/// The stepper simulateGroundTruth uses for `formulation` (for tools that simulate the truth alone).
MBOBS_VISIBLE std::unique_ptr<TimeStepper> makeGroundTruthStepper(const Model& model,
                                                                  const std::string& formulation);

/// Readings of `sensors` (attached to the truth model) at steps 1..N (the toolbox's
/// get_current_observations): sensor k reads at step i when t_i + 10⁻⁶·p_k ≥ t_last,k + p_k (p_k =
/// 0: every step), with Gaussian noise of the sensor's σ. One normal variate per channel is drawn
/// at every step, reading or not, in channel order, so the noise of a channel does not depend on
/// the others' rates. Element i−1 holds step i.
MBOBS_VISIBLE std::vector<Measurement> synthesizeMeasurements(const SensorSet& sensors,
                                                              const GroundTruth& groundTruth,
                                                              std::uint64_t seed);

/// RMSE per DOF over steps 1..N of the independent coordinates (no angle wrapping).
struct DofErrors {
  Eigen::VectorXd position, velocity, acceleration;
  double meanPosition() const { return position.mean(); }
  double meanVelocity() const { return velocity.mean(); }
  double meanAcceleration() const { return acceleration.mean(); }
};

struct EstimationResult {
  DofErrors filter;
  DofErrors uncorrected;
  double microsecondsPerStep = 0.0;  ///< median over the timing repetitions
  double realTimeFactor = 0.0;       ///< simulated seconds per wall-clock second
  FilterHealth health;
  bool diverged = false;             ///< the estimate became non-finite
  Eigen::Index divergedAtStep = -1;
  std::string message;               ///< why it diverged, if it did
  /// Mean over steps of the squared Mahalanobis distance (NEES) of the true error in the
  /// filter's estimated quantities, and the number of quantities it covers.
  double neesMean = 0.0;
  int neesDimension = 0;
  /// Mean over the steps that applied readings of the filter's normalized innovation squared
  /// (Filter::lastNis), and the mean number of channels those steps applied (the NIS's expected
  /// value for a consistent filter). NaN and 0 if the filter reports no NIS.
  double nisMean = std::numeric_limits<double>::quiet_NaN();
  double nisChannelsMean = 0.0;
  /// Estimated states, row i = step i (row 0 the initial estimate), when requested.
  Eigen::MatrixXd q, qp, qpp;
  /// Standard deviations of z, ż from the covariance, row i = step i (NaN if not estimated).
  Eigen::MatrixXd positionStd, velocityStd;
};

struct EstimationOptions {
  int timingRepetitions = 1;  ///< the run is repeated this many times; the median time is kept
  bool keepHistory = false;   ///< fill EstimationResult::q, qp, qpp and the std columns
  /// Called after each step of the recorded (first) repetition that kept a finite estimate,
  /// outside the timed part, with the step index (1..N) and the filter: for quantities the
  /// caller derives from the estimate and its covariance (a model output's σ).
  std::function<void(Eigen::Index step, const Filter& filter)> onRecordedStep;
};

/// The setup a filter gets in this protocol: the filter model, its sensors, κ·σ, the initial
/// estimate of the toolbox's mbeEstimatorFilterBase (position problem, velocity problem, matrix-R
/// accelerations on the filter model) and Δt.
MBOBS_VISIBLE FilterSetup makeFilterSetup(const Model& filterModel, const SensorSet& filterSensors,
                                          const Eigen::VectorXd& stdScale, double dt,
                                          const nlohmann::json& parameters);

/// Runs a fresh filter from `makeFilter` (uninitialised; initialize(setup) is called here)
/// through every step, timingRepetitions times. Only the filter steps are timed, with a
/// monotonic clock; accuracy comes from the first repetition (all are identical). A filter
/// whose estimate becomes non-finite, or that throws NumericalError, stops there and the
/// result is marked diverged (the errors cover the steps before it).
MBOBS_VISIBLE EstimationResult runEstimation(
    const std::function<std::unique_ptr<Filter>()>& makeFilter, const FilterSetup& setup,
    const GroundTruth& groundTruth, const std::vector<Measurement>& measurements,
    const EstimationOptions& options);

}  // namespace mbobs

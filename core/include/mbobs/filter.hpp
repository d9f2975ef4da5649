#pragma once
/// A state observer that corrects a multibody model with sensor readings.
///
/// Lifecycle: a plugin factory creates the filter; initialize() gives it the filter's model
/// (the "bad" model, which outlives the filter), the installed sensors, the initial estimate and
/// its parameters, and sizes every workspace; then step() is called once per Δt and must not
/// allocate. Parameters omitted from FilterSetup::parameters take the filter's defaults for
/// the model (the values of the toolbox's demo_run_observer_offline.m for "fourbar" and "fivebar").
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "mbobs/model.hpp"
#include "mbobs/sensor_set.hpp"
#include "mbobs/state.hpp"

namespace mbobs {

struct FilterSetup {
  const Model* model = nullptr;        ///< the filter's model; outlives the filter
  const SensorSet* sensors = nullptr;  ///< installed on `model`; outlives the filter
  /// σ used by the filter per channel (κ·σ of the sensors, κ as sensors_std_magnification4filter).
  Eigen::VectorXd measurementStd;
  State initial;                       ///< initial estimate, consistent with the constraints
  double dt = 5e-3;                    ///< step, s
  nlohmann::json parameters = nlohmann::json::object();  ///< filter-specific
  /// Mahalanobis gate per channel (size 0 = no gate anywhere; an entry 0 = no gate on that
  /// channel): a reading whose ν² / (h P hᵀ + σ²) exceeds it is rejected and counted in
  /// FilterHealth::gated. A χ² threshold with one degree of freedom: 3.84 rejects 5 % of
  /// readings that do fit the filter's model, 6.63 1 %, 10.83 0.1 %. Filters that support it
  /// say so; the others reject a non-empty gate.
  Eigen::VectorXd gateChi2;
};

/// Where the estimated quantities sit in the covariance: index in P of z_i, ż_i, z̈_i for each
/// DOF i, or −1 if the filter does not estimate it.
struct CovarianceLayout {
  std::vector<int> position, velocity, acceleration;
};

/// Counters of numerical trouble over a run, reported as "health" (never hidden).
struct FilterHealth {
  long updates = 0;                    ///< steps with at least one reading applied
  long skippedNonFinite = 0;           ///< measurement channels skipped for NaN/Inf
  long notPositiveDefinite = 0;        ///< steps whose covariance failed a Cholesky test
  long nonConvergedIterations = 0;     ///< inner iterations that hit their limit
  long gated = 0;                      ///< readings rejected by a Mahalanobis gate
};

/// A parameter that `mbobs tune` may search: its key in FilterSetup::parameters and the bounds of
/// the search, which runs on a log scale (0 < lower < upper, in the key's own units). A filter
/// lists the keys it reads whose values are noise intensities (variances, PSDs); bounds are
/// documented with the keys (docs/tuning.md).
struct TunableParameter {
  std::string key;
  double lower = 0.0, upper = 0.0;
};

class MBOBS_VISIBLE Filter {
public:
  virtual ~Filter();
  virtual std::string name() const = 0;
  /// Throws InputError for an unknown or invalid parameter (naming it).
  virtual void initialize(const FilterSetup& setup) = 0;
  /// Advance the estimate from t to t + Δt and apply the readings available at t + Δt.
  virtual void step(const Measurement& measurement) = 0;
  /// The current best full state (q, q̇, q̈, t) of the model.
  virtual const State& estimate() const = 0;
  /// The covariance of the filter's own state (layout() says which entries are what).
  virtual const Eigen::MatrixXd& covariance() const = 0;
  virtual CovarianceLayout layout() const = 0;
  /// The parameters in force after defaults were applied (for the manifest).
  virtual nlohmann::json resolvedParameters() const = 0;
  virtual FilterHealth health() const { return {}; }
  /// Innovation ν = y − ŷ of the last step's applied channels, in channel order (size 0 if none).
  virtual Eigen::VectorXd lastInnovation() const { return {}; }
  /// Normalized innovation squared νᵀ S⁻¹ ν of the last step (S the innovation covariance the
  /// filter used; expected value: lastInnovation().size() for a consistent filter). NaN if the
  /// step applied no reading or the filter has no such S.
  virtual double lastNis() const { return std::numeric_limits<double>::quiet_NaN(); }
  /// The parameters a tuner may search (empty: none). Callable before initialize().
  virtual std::vector<TunableParameter> tunableParameters() const { return {}; }
};

}  // namespace mbobs

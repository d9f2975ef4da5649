#pragma once
/// An estimator over a whole run, not a filter: it sees every reading before it gives any
/// estimate (an offline smoother such as BatchMRF, the toolbox's mbeEstimatorBatchMRF). A batch
/// estimator plugin is registered as a filter plugin whose object also implements this
/// interface, so an experiment lists it beside the filters and the runner scores, reports and
/// writes it with the same code, on simulated studies and on recorded logs. runEstimation
/// (estimation.hpp) sees the interface and then:
///  1. calls initialize(setup) (Filter: the model, sensors, κσ, Δt, initial estimate, options);
///  2. calls estimateAll(readings) once, timed: the cost of the whole run (µs per step = this
///     time / N);
///  3. calls step() N times, untimed: each step replays the next step's estimate, so estimate()
///     and covariance() (with layout()) are those of step i after the i-th call.
#include <vector>

#include "mbobs/sensor_set.hpp"

namespace mbobs {

class MBOBS_VISIBLE BatchEstimator {
public:
  virtual ~BatchEstimator();
  /// Estimate steps 1..N from `readings` (element i−1 = step i, as runEstimation's). Throws
  /// NumericalError if the estimate cannot be computed (the run is then reported diverged).
  virtual void estimateAll(const std::vector<Measurement>& readings) = 0;
};

}  // namespace mbobs

#pragma once
/// A sensor: a measurement function h(q, q̇, q̈) with `dimension()` channels, its analytic
/// Jacobians, the standard deviation of its noise per channel and its sampling period.
/// Sensors are immutable after construction and attach to a model by its named bodies and
/// coordinates (Model::planarBody), so users never write coordinate indices.
#include <string>

#include <Eigen/Core>

#include "mbobs/model.hpp"

namespace mbobs {

class MBOBS_VISIBLE Sensor {
public:
  virtual ~Sensor();

  /// Plugin name plus attachment, e.g. "gyroscope:coupler".
  virtual std::string name() const = 0;
  /// Number of scalar channels (1 for every sensor of the linkage study).
  virtual int dimension() const = 0;
  /// Physical unit of each channel, for reports ("rad/s", "m/s^2", "rad").
  virtual std::string unit() const = 0;
  /// y = h(q, q̇, q̈) (dimension()).
  virtual void measure(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp,
                       VectorRef y) const = 0;
  /// ∂h/∂q, ∂h/∂q̇, ∂h/∂q̈ (each dimension() × n), all at (q, q̇, q̈).
  virtual void jacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, MatrixRef hq,
                         MatrixRef hqp, MatrixRef hqpp) const = 0;
  /// measure() and jacobians() at the same (q, q̇, q̈) in one call, for filters that linearise
  /// where they predict: a sensor whose h and Jacobians share intermediate terms overrides it to
  /// evaluate them once. Must give exactly what the two calls give. Default: the two calls.
  virtual void measureWithJacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, VectorRef y,
                                    MatrixRef hq, MatrixRef hqp, MatrixRef hqpp) const;
  /// Whether h depends on q̈ (accelerometers); lets filters skip work when it does not.
  virtual bool dependsOnAcceleration() const { return false; }

  /// Whether the device gives a reading at time t (s) at all, apart from its sampling period:
  /// false inside an outage window. Default: always.
  virtual bool readsAt(double /*t*/) const { return true; }
  /// Turns h + noise into what the device reports: quantization (a Hall sensor's pulse count)
  /// and channels it withholds (a GPS course below its speed threshold: available = false).
  /// Called once per reading when measurements are synthesized. Default: nothing.
  virtual void finishReading(VectorRef /*y*/,
                             Eigen::Ref<Eigen::Array<bool, Eigen::Dynamic, 1>> /*available*/) const {}
  /// The innovation ν = measured − predicted (dimension()). Angle channels override it to wrap
  /// ν into (−π, π] (a GPS course). Default: the plain difference.
  virtual void innovation(ConstVectorRef measured, ConstVectorRef predicted, VectorRef nu) const {
    nu = measured - predicted;
  }

  /// Noise standard deviation per channel, in the channel's unit.
  const Eigen::VectorXd& noiseStd() const { return noiseStd_; }
  /// Seconds between readings; 0 means a reading at every estimator step.
  double samplePeriod() const { return samplePeriod_; }

protected:
  Sensor(Eigen::VectorXd noiseStd, double samplePeriod);

private:
  Eigen::VectorXd noiseStd_;
  double samplePeriod_;
};

}  // namespace mbobs

#pragma once
/// The ordered list of sensors installed on a model: stacked measurement vector, noise and
/// Jacobians, and which channels have a reading at a given step.
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "mbobs/sensor.hpp"

namespace mbobs {

/// The readings available at one estimator step. `values` and `available` have one entry per
/// channel of the SensorSet; a channel without a reading has available = false (its value is
/// unspecified). Sized once per run.
struct Measurement {
  Eigen::VectorXd values;
  Eigen::Array<bool, Eigen::Dynamic, 1> available;

  Measurement() = default;
  explicit Measurement(Eigen::Index channels)
      : values(Eigen::VectorXd::Zero(channels)),
        available(Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(channels, false)) {}
  bool any() const { return available.any(); }
  Eigen::Index count() const { return available.count(); }
};

class MBOBS_VISIBLE SensorSet {
public:
  SensorSet();
  ~SensorSet();
  SensorSet(SensorSet&&) noexcept;
  SensorSet& operator=(SensorSet&&) noexcept;

  void add(std::unique_ptr<Sensor> sensor);
  std::size_t size() const { return sensors_.size(); }
  const Sensor& operator[](std::size_t i) const { return *sensors_[i]; }
  /// Total channels (rows of y and of the Jacobians).
  int dimension() const { return dimension_; }
  /// First channel of sensor i.
  int offset(std::size_t i) const { return offsets_[i]; }
  /// Noise σ of every channel, stacked.
  Eigen::VectorXd noiseStd() const;
  bool dependsOnAcceleration() const;

  /// Stacked y (dimension()).
  void measure(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, VectorRef y) const;
  /// Stacked Jacobians (dimension() × n each).
  void jacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, MatrixRef hq,
                 MatrixRef hqp, MatrixRef hqpp) const;

  /// The same for the sensors with a reading only: those with at least one channel available
  /// (`available`: one flag per channel, Measurement::available). The rows of the others are
  /// left as they were, so an estimator must read only the rows of available channels; at the
  /// steps without a GPS fix, say, its model is not evaluated.
  void measure(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, VectorRef y,
               const Eigen::Array<bool, Eigen::Dynamic, 1>& available) const;
  void jacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, MatrixRef hq,
                 MatrixRef hqp, MatrixRef hqpp, const Eigen::Array<bool, Eigen::Dynamic, 1>& available) const;
  /// Both, through each sensor's Sensor::measureWithJacobians (one evaluation of what h and its
  /// Jacobians share).
  void measureWithJacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, VectorRef y, MatrixRef hq,
                            MatrixRef hqp, MatrixRef hqpp,
                            const Eigen::Array<bool, Eigen::Dynamic, 1>& available) const;

  /// Stacked innovation ν = measured − predicted, each sensor's own (angle channels wrapped).
  void innovation(ConstVectorRef measured, ConstVectorRef predicted, VectorRef nu) const;

private:
  bool hasReading(std::size_t i, const Eigen::Array<bool, Eigen::Dynamic, 1>& available) const {
    return available.segment(offsets_[i], sensors_[i]->dimension()).any();
  }
  std::vector<std::unique_ptr<Sensor>> sensors_;
  std::vector<int> offsets_;
  int dimension_ = 0;
};

}  // namespace mbobs

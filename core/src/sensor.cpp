#include <cmath>

#include "mbobs/sensor.hpp"

namespace mbobs {

Sensor::Sensor(Eigen::VectorXd noiseStd, double samplePeriod)
    : noiseStd_(std::move(noiseStd)), samplePeriod_(samplePeriod) {
  if (!(noiseStd_.array() >= 0.0).all() || !noiseStd_.allFinite())
    throw InputError("sensor noise standard deviation must be finite and non-negative");
  if (!(samplePeriod_ >= 0.0) || !std::isfinite(samplePeriod_))
    throw InputError("sensor sampling period must be finite and non-negative (0 = every step)");
}

Sensor::~Sensor() = default;

void Sensor::measureWithJacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, VectorRef y,
                                  MatrixRef hq, MatrixRef hqp, MatrixRef hqpp) const {
  measure(q, qp, qpp, y);
  jacobians(q, qp, qpp, hq, hqp, hqpp);
}

}  // namespace mbobs

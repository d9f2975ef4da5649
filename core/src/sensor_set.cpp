#include "mbobs/sensor_set.hpp"

namespace mbobs {

SensorSet::SensorSet() = default;
SensorSet::~SensorSet() = default;
SensorSet::SensorSet(SensorSet&&) noexcept = default;
SensorSet& SensorSet::operator=(SensorSet&&) noexcept = default;

void SensorSet::add(std::unique_ptr<Sensor> sensor) {
  offsets_.push_back(dimension_);
  dimension_ += sensor->dimension();
  sensors_.push_back(std::move(sensor));
}

Eigen::VectorXd SensorSet::noiseStd() const {
  Eigen::VectorXd out(dimension_);
  for (std::size_t i = 0; i < sensors_.size(); ++i)
    out.segment(offsets_[i], sensors_[i]->dimension()) = sensors_[i]->noiseStd();
  return out;
}

bool SensorSet::dependsOnAcceleration() const {
  for (const auto& s : sensors_)
    if (s->dependsOnAcceleration()) return true;
  return false;
}

void SensorSet::measure(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, VectorRef y) const {
  for (std::size_t i = 0; i < sensors_.size(); ++i)
    sensors_[i]->measure(q, qp, qpp, y.segment(offsets_[i], sensors_[i]->dimension()));
}

void SensorSet::innovation(ConstVectorRef measured, ConstVectorRef predicted, VectorRef nu) const {
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    const int rows = sensors_[i]->dimension();
    sensors_[i]->innovation(measured.segment(offsets_[i], rows), predicted.segment(offsets_[i], rows),
                            nu.segment(offsets_[i], rows));
  }
}

void SensorSet::jacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, MatrixRef hq,
                          MatrixRef hqp, MatrixRef hqpp) const {
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    const int rows = sensors_[i]->dimension();
    sensors_[i]->jacobians(q, qp, qpp, hq.middleRows(offsets_[i], rows),
                           hqp.middleRows(offsets_[i], rows), hqpp.middleRows(offsets_[i], rows));
  }
}

void SensorSet::measure(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, VectorRef y,
                        const Eigen::Array<bool, Eigen::Dynamic, 1>& available) const {
  for (std::size_t i = 0; i < sensors_.size(); ++i)
    if (hasReading(i, available)) sensors_[i]->measure(q, qp, qpp, y.segment(offsets_[i], sensors_[i]->dimension()));
}

void SensorSet::jacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, MatrixRef hq,
                          MatrixRef hqp, MatrixRef hqpp,
                          const Eigen::Array<bool, Eigen::Dynamic, 1>& available) const {
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    if (!hasReading(i, available)) continue;
    const int rows = sensors_[i]->dimension();
    sensors_[i]->jacobians(q, qp, qpp, hq.middleRows(offsets_[i], rows),
                           hqp.middleRows(offsets_[i], rows), hqpp.middleRows(offsets_[i], rows));
  }
}

void SensorSet::measureWithJacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, VectorRef y,
                                     MatrixRef hq, MatrixRef hqp, MatrixRef hqpp,
                                     const Eigen::Array<bool, Eigen::Dynamic, 1>& available) const {
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    if (!hasReading(i, available)) continue;
    const int rows = sensors_[i]->dimension();
    sensors_[i]->measureWithJacobians(q, qp, qpp, y.segment(offsets_[i], rows), hq.middleRows(offsets_[i], rows),
                                      hqp.middleRows(offsets_[i], rows), hqpp.middleRows(offsets_[i], rows));
  }
}

}  // namespace mbobs

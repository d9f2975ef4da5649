#include "mbobs/batch_estimator.hpp"

namespace mbobs {
BatchEstimator::~BatchEstimator() = default;  // the key function: one typeinfo, in mbobs_core
}  // namespace mbobs

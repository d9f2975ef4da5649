#pragma once
// The tests' name for the core's ForwardingModel (core/include/mbobs/forwarding_model.hpp): a
// model that changes one aspect of another (its force Jacobians, a sparsity pattern).
#include "mbobs/forwarding_model.hpp"

namespace mbobs_test {

using ForwardingModel = mbobs::ForwardingModel;

}  // namespace mbobs_test

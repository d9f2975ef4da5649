#pragma once
/// errorEKF_EJ: the toolbox's mbeEstimatorIncrManifold_full_jac, errorEKF with the exact
/// transition Jacobian rebuilt at every step at the previous corrected estimate. It is errorEKF
/// with "transition": "exact" (error_ekf.hpp), which it fixes; every other errorEKF key applies.
#include "error_ekf.hpp"

namespace mbobs::filters {

inline ErrorEkfVariant errorEkfEj() { return {"errorEKF_EJ", {{"transition", "exact"}}, false}; }

}  // namespace mbobs::filters

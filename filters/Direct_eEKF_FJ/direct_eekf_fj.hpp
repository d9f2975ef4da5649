#pragma once
/// Direct_eEKF_FJ: the toolbox's mbeEstimatorDirect_eEKF_FJ, the direct twin of errorEKF_EJ. Its
/// state is the absolute X = [z; ż] of the DOFs: X⁻ = the multibody step's, the same F, P, H and
/// K as errorEKF_EJ, X⁺ = X⁻ + Kν; the simulation is corrected as errorEKF's with δz = z⁺ − z_MB,
/// δż = ż⁺ − ż_MB (absolute_state.hpp). Numerically errorEKF_EJ to round-off. errorEKF with
/// "transition": "exact", which it fixes; every other errorEKF key applies.
#include "error_ekf.hpp"

namespace mbobs::filters {

inline ErrorEkfVariant directEekfFj() { return {"Direct_eEKF_FJ", {{"transition", "exact"}}, true}; }

}  // namespace mbobs::filters

#pragma once
/// Direct_eEKF_FE: the toolbox's mbeEstimatorDirect_eEKF_FE, the direct twin of errorEKF_FE
/// (error_ekf_fe.hpp). Its state is the absolute X = [z; ż; z̈] of the DOFs: X⁻ = the multibody
/// step's, the same F, Q_d, P, H and K, X⁺ = X⁻ + Kν; q = q_MB + R(q_MB)(z⁺ − z_MB), q̇ from ż⁺,
/// Qm += M̄·(z̈⁺ − z̈_MB) and q̈ from z̈⁺ (absolute_state.hpp): errorEKF_FE to round-off, but for
/// the demo tuning, which gives it the five-bar's generic plant noise (configs/tuning).
#include <memory>

#include "error_ekf_fe.hpp"

namespace mbobs::filters {

inline std::unique_ptr<ErrorEkfFe> makeDirectEekfFe() { return std::make_unique<ErrorEkfFe>("Direct_eEKF_FE", true); }

}  // namespace mbobs::filters

#pragma once
/// AerrorEKF: the toolbox's mbeEstimatorIncrManifold_AerrorEKF, errorEKF_FE (error_ekf_fe.hpp)
/// with its plant noise re-estimated from the corrections (adaptive_plant_noise.hpp). Keys:
/// errorEKF_FE's, "adaptation_window", "adaptation_form".
#include <memory>

#include "adaptive_plant_noise.hpp"
#include "error_ekf_fe.hpp"

namespace mbobs::filters {

inline std::unique_ptr<ErrorEkfFe> makeAerrorEkf() {
  return std::make_unique<ErrorEkfFe>("AerrorEKF", false, std::make_unique<AdaptivePlantNoise>());
}

}  // namespace mbobs::filters

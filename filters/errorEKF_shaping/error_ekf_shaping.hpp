#pragma once
/// errorEKF_shaping: the toolbox's mbeEstimatorIncrManifold_errorEKF_shaping, errorEKF_FE
/// (error_ekf_fe.hpp) with a coloured plant-noise state and its adapted weights
/// (shaped_plant_noise.hpp). The covariance it reports is the whole augmented one (6f); its
/// layout points into the [δz; δż; δz̈] block, as the toolbox reports that block.
#include <memory>

#include "error_ekf_fe.hpp"
#include "shaped_plant_noise.hpp"

namespace mbobs::filters {

inline std::unique_ptr<ErrorEkfFe> makeErrorEkfShaping() {
  return std::make_unique<ErrorEkfFe>("errorEKF_shaping", false, std::make_unique<ShapedPlantNoise>());
}

}  // namespace mbobs::filters

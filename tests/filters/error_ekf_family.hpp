#pragma once
// The toolbox's errorEKF family beside errorEKF and errorEKF_FE, as the tests build them:
// errorEKF_EJ, Direct_eEKF_FJ, Direct_eEKF_FE, AerrorEKF, errorEKF_shaping.
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "aerror_ekf.hpp"
#include "direct_eekf_fe.hpp"
#include "direct_eekf_fj.hpp"
#include "error_ekf_ej.hpp"
#include "error_ekf_shaping.hpp"

namespace testing {

struct FamilyMember {
  std::string name;
  std::function<std::unique_ptr<mbobs::Filter>()> make;
  // The toolbox's demo under GNU Octave, four-bar coupler gyro (one realisation): RMSE z, ż, z̈ of
  // errorEKF for the 2f filters, of errorEKF_FE for the force-estimating ones (their magnitude).
  std::array<double, 3> magnitude;
  nlohmann::json fourbarParameters = nlohmann::json::object();
};

inline constexpr std::array<double, 3> kErrorEkfRow{0.0464172, 0.0256631, 0.469822};
inline constexpr std::array<double, 3> kErrorEkfFeRow{0.00678125, 0.00477142, 0.0963516};

inline std::vector<FamilyMember> errorEkfFamily() {
  return {{"errorEKF_EJ", [] { return std::make_unique<mbobs::filters::ErrorEkf>(mbobs::filters::errorEkfEj()); }, kErrorEkfRow},
          {"Direct_eEKF_FJ", [] { return std::make_unique<mbobs::filters::ErrorEkf>(mbobs::filters::directEekfFj()); }, kErrorEkfRow},
          {"Direct_eEKF_FE", [] { return mbobs::filters::makeDirectEekfFe(); }, kErrorEkfFeRow},
          // The demo gives AerrorEKF the generic plant noise on the four-bar (toolbox behaviour #19),
          // with which seed 3 loses track (docs/filters.md); started from errorEKF_FE's, it tracks.
          {"AerrorEKF", [] { return mbobs::filters::makeAerrorEkf(); }, kErrorEkfFeRow,
           {{"transition_noise_zpp", 0.0022907446432425577}}},
          {"errorEKF_shaping", [] { return mbobs::filters::makeErrorEkfShaping(); }, kErrorEkfFeRow}};
}

}  // namespace testing

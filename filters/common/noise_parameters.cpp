#include "noise_parameters.hpp"

#include <numbers>

#include <nlohmann/json.hpp>

namespace mbobs::filters {
namespace {
constexpr double deg(double degrees) { return degrees * std::numbers::pi / 180.0; }
}  // namespace

NoiseParameters NoiseParameters::defaultsFor(const std::string& filter, const std::string& model) {
  // Class defaults of the reference (spec §6.0).
  NoiseParameters p{deg(5) * deg(5), deg(5) * deg(5), deg(5) * deg(5),
                    deg(1) * deg(1), deg(50) * deg(50), deg(100) * deg(100)};
  const bool fe = filter == "errorEKF_FE";
  if (model == "fourbar") {
    p.transitionNoiseZ = 0.0;
    p.transitionNoiseZp = 0.0;
    if (filter == "CEKF") {
      p.transitionNoiseZ = deg(1) * deg(1);  // unused by CEKF
      p.transitionNoiseZpp = deg(100) * 0.0035 * 15 * 8;  // 0.733038286
    } else if (fe) {
      p.transitionNoiseZpp = deg(3.5 * 1.5) / 40;  // 0.00229074464
    } else {
      p.transitionNoiseZpp = deg(100) * 0.0035 * 15;  // 0.0916297857
    }
  } else if (model == "fivebar") {
    p.transitionNoiseZ = 0.0;
    p.transitionNoiseZp = 0.0;
    if (filter == "CEKF") {
      p.transitionNoiseZpp = deg(100) * 0.035 * 1.5;  // 0.0916297857
      p.initVarZ = 1.3e-5;
      p.initVarZp = 1.3e-3;
    } else if (filter == "SCKF") {
      p.transitionNoiseZpp = deg(3.5) * 250;  // 15.2716310
    } else if (fe) {
      p.transitionNoiseZpp = deg(3.5) * 9 / 5;  // 0.109955743
    } else {
      p.transitionNoiseZpp = deg(3.5) * 9;  // 0.549778714
    }
  }
  return p;
}

NoiseParameters NoiseParameters::read(JsonReader& r, const NoiseParameters& d) {
  NoiseParameters p;
  p.initVarZ = r.nonNegativeNumber("init_var_z", d.initVarZ);
  p.initVarZp = r.nonNegativeNumber("init_var_zp", d.initVarZp);
  p.initVarZpp = r.nonNegativeNumber("init_var_zpp", d.initVarZpp);
  p.transitionNoiseZ = r.nonNegativeNumber("transition_noise_z", d.transitionNoiseZ);
  p.transitionNoiseZp = r.nonNegativeNumber("transition_noise_zp", d.transitionNoiseZp);
  p.transitionNoiseZpp = r.nonNegativeNumber("transition_noise_zpp", d.transitionNoiseZpp);
  return p;
}

void NoiseParameters::writeTo(nlohmann::json& out) const {
  out["init_var_z"] = initVarZ;
  out["init_var_zp"] = initVarZp;
  out["init_var_zpp"] = initVarZpp;
  out["transition_noise_z"] = transitionNoiseZ;
  out["transition_noise_zp"] = transitionNoiseZp;
  out["transition_noise_zpp"] = transitionNoiseZpp;
}

Eigen::MatrixXd vanLoanPlantNoise(int f, double qa, double qb, double dt) {
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(2 * f, 2 * f);
  for (int i = 0; i < f; ++i) {
    Q(i, i) = qa * dt + qb * dt * dt * dt / 3.0;
    Q(i, f + i) = Q(f + i, i) = qb * dt * dt / 2.0;
    Q(f + i, f + i) = qb * dt;
  }
  return Q;
}

}  // namespace mbobs::filters

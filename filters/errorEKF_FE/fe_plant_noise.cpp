#include "fe_plant_noise.hpp"

#include "error_ekf_fe_parameters.hpp"

namespace mbobs::filters {

ParameterList WhitePlantNoise::parameters() const { return kErrorEkfFeParameters; }

FePlantNoise::~FePlantNoise() = default;

void WhitePlantNoise::initialize(int dofs, double transitionNoiseZpp, Eigen::MatrixXd&) {
  const int f = dofs;
  Qd_ = Eigen::MatrixXd::Zero(3 * f, 3 * f);
  Qd_.diagonal().segment(2 * f, f).setConstant(transitionNoiseZpp);
}

bool WhitePlantNoise::predict(const Eigen::MatrixXd& F, Eigen::MatrixXd& P, Eigen::VectorXd&,
                              Eigen::MatrixXd& scratch) {
  scratch.noalias() = F * P;
  P.noalias() = scratch * F.transpose();
  P += Qd_;
  return false;
}

}  // namespace mbobs::filters

#include "cekf_tr.hpp"

#include <nlohmann/json.hpp>

#include "cekf_tr_parameters.hpp"
#include "mbobs/error.hpp"

namespace mbobs::filters {

CekfOptions CekfTr::defaultOptions() const {
  CekfOptions o;
  o.tolerance = 1e-7;
  return o;
}

ParameterList CekfTr::declaredParameters() const { return kCekfTrParameters; }

void CekfTr::initialize(const FilterSetup& setup) {
  Cekf::initialize(setup);
  if (riccatiSubsteps_ != 1)
    throw InputError(parametersLocation() + "/riccati_substeps: expected 1 (CEKF_TR's Riccati step is "
                     "trapezoidal, inside the Newton iteration), got " + std::to_string(riccatiSubsteps_));
  const int f = model_->dofCount();
  const int p = sensors_->dimension();
  HaPrev_.resize(p, 2 * f);
  PdotNext_.resize(2 * f, 2 * f);
  HPprev_.resize(p, 2 * f);
  WHP_.resize(p, 2 * f);
}

const Eigen::MatrixXd& CekfTr::newtonSensorJacobian(bool /*current*/) { return HaPrev_; }

void CekfTr::riccatiDerivative(const Eigen::MatrixXd& P, int k, Eigen::MatrixXd& out) {
  FP_.noalias() = F_ * P;
  out = FP_ + FP_.transpose();
  out += Qc_;
  if (k == 0) return;
  auto HP = HPprev_.topRows(k);
  auto WHP = WHP_.topRows(k);
  HP.noalias() = HaPrev_.topRows(k) * P;
  for (int j = 0; j < k; ++j) WHP.row(j) = HP.row(j) / variance_[channels_[j]];
  out.noalias() -= HP.transpose() * WHP;
}

void CekfTr::refreshNewton(int iteration, int k, double tNext) {
  const int f = model_->dofCount();
  if (iteration == 1 && k > 0) {
    // H at the previous step's (q, q̇, q̈), kept for the rest of the step.
    evaluateJacobian(state_.q, state_.qp, state_.qpp, state_.t);
    HaPrev_.topRows(k) = Ha_.topRows(k);
  }
  // F at the iterate, z̈ = Ẋ⁺_ż.
  zpp_ = Xdn_.tail(f);
  deriv_->kinematics().setConfiguration(qn_);
  linearise(qn_, qpn_, tNext);
  // Trapezoidal Riccati: P⁺ = P + Δt/2 (Ṗ + Ṗ⁺), Ṗ = Pdot_ of CEKF's step 2 (one substep).
  riccatiDerivative(Pn_, k, PdotNext_);
  PdotNext_ += Pdot_;
  Pn_ = P_;
  Pn_ += (0.5 * dt_) * PdotNext_;
  symmetrize(Pn_);
  if (k > 0) {
    auto K = K_.leftCols(k);
    K.noalias() = Pn_ * HaPrev_.topRows(k).transpose();
    for (int j = 0; j < k; ++j) K.col(j) /= variance_[channels_[j]];
  }
  residual();
}

}  // namespace mbobs::filters

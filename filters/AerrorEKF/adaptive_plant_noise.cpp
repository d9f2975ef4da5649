#include "adaptive_plant_noise.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "choice.hpp"

namespace mbobs::filters {
namespace {
const Names<bool> kTransitions{{"current", false}, {"previous", true}};
}  // namespace

void AdaptivePlantNoise::read(JsonReader& reader, const Model&, const std::string&) {
  window_ = reader.integer("adaptation_window", window_);
  if (window_ < 1)
    throw InputError(reader.locationOf("adaptation_window") + ": expected an integer ≥ 1, got " +
                     std::to_string(window_));
  const std::string transition = reader.string("adaptation_transition", "current");
  previousTransition_ = chosen(reader, "adaptation_transition", transition, kTransitions);
}

void AdaptivePlantNoise::writeTo(nlohmann::json& out) const {
  out["adaptation_window"] = window_;
  out["adaptation_transition"] = nameOf(previousTransition_, kTransitions);
}

void AdaptivePlantNoise::initialize(int dofs, double transitionNoiseZpp, Eigen::MatrixXd& P) {
  f_ = dofs;
  const int size = 3 * f_;
  Qd_ = Eigen::MatrixXd::Zero(size, size);
  Qd_.diagonal().tail(f_).setConstant(transitionNoiseZpp);
  estimates_ = Eigen::MatrixXd::Zero(f_, window_);
  previousP_ = P;
  previousF_ = Eigen::MatrixXd::Identity(size, size);
  stepBeforeP_ = P;
  column_.resize(size);
  updates_ = 0;
  stored_ = next_ = 0;
}

bool AdaptivePlantNoise::predict(const Eigen::MatrixXd& F, Eigen::MatrixXd& P, Eigen::VectorXd&,
                                 Eigen::MatrixXd& scratch) {
  stepBeforeP_ = P;
  scratch.noalias() = F * P;
  P.noalias() = scratch * F.transpose();
  P += Qd_;
  return false;
}

void AdaptivePlantNoise::corrected(const Eigen::VectorXd& posterior, const Eigen::MatrixXd& P,
                                   const Eigen::MatrixXd& F, bool updated) {
  if (!updated) return;
  if (updates_ > 0) {
    const Eigen::MatrixXd& Fr = previousTransition_ ? previousF_ : F;
    const Eigen::MatrixXd& Pr = previousTransition_ ? previousP_ : stepBeforeP_;
    // Only the δz̈ diagonal of Q̂ is kept: (F Pr Fᵀ)_ii = F_i Pr F_iᵀ, row by row.
    for (int i = 0; i < f_; ++i) {
      const int k = 2 * f_ + i;
      column_.noalias() = Pr * Fr.row(k).transpose();
      estimates_(i, next_) = posterior[k] * posterior[k] + P(k, k) - Fr.row(k).dot(column_);
    }
    next_ = (next_ + 1) % window_;
    stored_ = std::min(stored_ + 1, window_);
    for (int i = 0; i < f_; ++i)
      Qd_(2 * f_ + i, 2 * f_ + i) = std::abs(estimates_.row(i).head(stored_).sum() / stored_);
  }
  ++updates_;
  previousP_ = P;
  previousF_ = F;
}

}  // namespace mbobs::filters

#include "adaptive_plant_noise.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "aerror_ekf_parameters.hpp"
#include "choice.hpp"

namespace mbobs::filters {
namespace {
const Names<bool> kForms{{"textbook", false}, {"reference", true}};
}  // namespace

ParameterList AdaptivePlantNoise::parameters() const { return kAerrorEkfParameters; }

void AdaptivePlantNoise::read(JsonReader& reader, const Model&, const std::string&) {
  window_ = reader.integer("adaptation_window", window_);
  if (window_ < 1)
    throw InputError(reader.locationOf("adaptation_window") + ": expected an integer ≥ 1, got " +
                     std::to_string(window_));
  const std::string form = reader.string("adaptation_form", "textbook");
  reference_ = chosen(reader, "adaptation_form", form, kForms);
}

void AdaptivePlantNoise::writeTo(nlohmann::json& out) const {
  out["adaptation_window"] = window_;
  out["adaptation_form"] = nameOf(reference_, kForms);
}

void AdaptivePlantNoise::initialize(int dofs, double transitionNoiseZpp, Eigen::MatrixXd& P) {
  f_ = dofs;
  const int size = 3 * f_;
  Qd_ = Eigen::MatrixXd::Zero(size, size);
  Qd_.diagonal().tail(f_).setConstant(transitionNoiseZpp);
  estimates_ = Eigen::MatrixXd::Zero(f_, window_);
  previousP_ = P;
  previousF_ = Eigen::MatrixXd::Identity(size, size);
  span_ = Eigen::MatrixXd::Identity(size, size);
  product_.resize(size, size);
  column_.resize(size);
  updates_ = 0;
  stepsSinceUpdate_ = 0;
  stored_ = next_ = 0;
}

bool AdaptivePlantNoise::predict(const Eigen::MatrixXd& F, Eigen::MatrixXd& P, Eigen::VectorXd&,
                                 Eigen::MatrixXd& scratch) {
  product_.noalias() = F * span_;  // Φ of the steps since the last update
  span_ = product_;
  ++stepsSinceUpdate_;
  scratch.noalias() = F * P;
  P.noalias() = scratch * F.transpose();
  P += Qd_;
  return false;
}

void AdaptivePlantNoise::corrected(const Eigen::VectorXd& posterior, const Eigen::MatrixXd& P,
                                   const Eigen::MatrixXd& F, bool updated) {
  if (!updated) return;
  if (updates_ > 0) {
    const Eigen::MatrixXd& Phi = reference_ ? previousF_ : span_;
    const double k = reference_ ? 1.0 : static_cast<double>(stepsSinceUpdate_);
    // Only the δz̈ diagonal of Q̂ is kept: (Φ P⁺_prev Φᵀ)_ii = Φ_i P⁺_prev Φ_iᵀ, row by row.
    for (int i = 0; i < f_; ++i) {
      const int r = 2 * f_ + i;
      column_.noalias() = previousP_ * Phi.row(r).transpose();
      estimates_(i, next_) = (posterior[r] * posterior[r] + P(r, r) - Phi.row(r).dot(column_)) / k;
    }
    next_ = (next_ + 1) % window_;
    stored_ = std::min(stored_ + 1, window_);
    for (int i = 0; i < f_; ++i)
      Qd_(2 * f_ + i, 2 * f_ + i) = std::abs(estimates_.row(i).head(stored_).sum() / stored_);
  }
  ++updates_;
  previousP_ = P;
  previousF_ = F;
  span_.setIdentity();
  stepsSinceUpdate_ = 0;
}

}  // namespace mbobs::filters

#pragma once
/// The constraint residuals of the full-state filters (SCKF, DIEKFpm, DEKFprojections), driving
/// constraints Φ(q) = b(t) included (Model::drivingTerms): position level Φ(q) − b(t) and
/// velocity level Φq q̇ − ḃ(t), both m, in the constraints' units (and per second). For a
/// model without driving constraints b ≡ 0 and nothing is subtracted, so the residuals are Φ(q)
/// and Φq q̇ bit for bit. A workspace: sized in initialize(), no allocation per step.
#include <Eigen/Core>

#include "mbobs/model.hpp"

namespace mbobs::filters {

class ConstraintResiduals {
public:
  /// Sizes b, ḃ, b̈ (m) for `model`, which must outlive this.
  void initialize(const Model& model);
  /// Selects the instant t (s) of b(t), ḃ(t) (evaluated here once, not per residual).
  void setTime(double t);
  /// phi = Φ(q) − b(t) (m).
  void position(ConstVectorRef q, VectorRef phi) const;
  /// Φq q̇ (m, the caller's product) ← Φq q̇ − ḃ(t).
  void offsetVelocity(VectorRef phiqTimesQp) const;

private:
  const Model* model_ = nullptr;
  bool driven_ = false;
  Eigen::VectorXd b_, bDot_, bDdot_;
};

}  // namespace mbobs::filters

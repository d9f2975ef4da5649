#pragma once
/// The direct twins of the error-state filters (the toolbox's mbeEstimatorDirect_eEKF_FJ and
/// mbeEstimatorDirect_eEKF_FE) keep the absolute state X of the DOFs instead of its error: the
/// prediction is X⁻ = the multibody step's [z; ż (; z̈)], the update X⁺ = X⁻ + Kν with the same
/// F, P, H and K, and the simulation is corrected by X⁺ − X⁻. That is the error-state filter's
/// δx = Kν up to round-off, which is what these filters differ by.
#include <Eigen/Core>

namespace mbobs::filters {

/// `dx` holds Kν on entry and X⁺ − X⁻ on return; `posterior` (sized as `prior`) gets X⁺ = X⁻ + Kν.
/// Allocates nothing when `posterior` is sized.
inline void throughAbsoluteState(const Eigen::VectorXd& prior, Eigen::VectorXd& dx, Eigen::VectorXd& posterior) {
  posterior = prior + dx;
  dx = posterior - prior;
}

}  // namespace mbobs::filters

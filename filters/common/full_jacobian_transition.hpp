#pragma once
/// The transition of the error-state filters with a full Jacobian (the toolbox's
/// mbeEstimatorIncrManifold_full_jac and _ace_full_jac and their direct twins): the Taylor step of
/// δz̈ ≈ A_z δz + A_ż δż over Δt added to F₀ = [I Δt·I (Δt²/2·I); 0 I (Δt·I); (0 0 I)]:
///   F += [Δt²/2·A_z, Δt²/2·A_ż; Δt·A_z, Δt·A_ż]  on the first 2f rows and columns,
/// A_z = ∂z̈/∂z, A_ż = ∂z̈/∂ż (f×f, DynamicDerivatives) at the previous corrected estimate.
#include <Eigen/Core>

namespace mbobs::filters {

/// F (2f×2f or 3f×3f, holding F₀ on entry) += the A_z, A_ż terms above; Δt in s.
void addFullJacobianTerms(Eigen::MatrixXd& F, const Eigen::MatrixXd& Az, const Eigen::MatrixXd& Azp, double dt);

}  // namespace mbobs::filters

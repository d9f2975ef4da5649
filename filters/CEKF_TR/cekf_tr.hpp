#pragma once
/// CEKF_TR: CEKF (cekf.hpp) with the Riccati equation discretised by the trapezoidal rule inside
/// the Newton iteration (the toolbox's mbeEstimatorCEKF_TR; the CEKF of Sanjurjo et al.,
/// Nonlinear Dyn. 88 (2017)).
///
/// Every step is CEKF's, except that at the start of each Newton iteration, at the iterate
/// (q⁺, q̇⁺) with z̈ = Ẋ⁺_ż:
///  - G_i = ∂R(:,i)/∂q, F21, F22 and F are evaluated again there (CEKF keeps them at the
///    previous estimate);
///  - Ṗ⁺ = F P⁺ + P⁺Fᵀ + Qc − P⁺HᵀRn⁻¹HP⁺ (the last term with readings) and
///    P⁺ = P + Δt/2·(Ṗ + Ṗ⁺), Ṗ CEKF's explicit-Euler derivative at the previous estimate;
///  - the gain K = P⁺HᵀRn⁻¹ is recomputed and the residual g with it;
/// where H = [dh/dz, dh/dż] is taken at the previous step's (q, q̇, q̈) for the Riccati term, the
/// gain and the K·H term of the Newton matrix (as the reference). ν is CEKF's, at the iterate.
///
/// Convergence (measured, four-bar with the coupler gyro, seed 1): the Newton matrix leaves out
/// how the recomputed gain moves with the iterate, so the iteration converges linearly (the
/// residual shrinks by about 0.88 per iteration) and about one step in six reaches
/// max_iterations (1000) before the 1e-7 tolerance: each counts one
/// FilterHealth::nonConvergedIterations, and the step costs about 0.9 ms. max_iterations = 50
/// moves the RMSE in the fifth digit (z 0.0546192 rad either way) at a tenth of the cost.
///
/// Parameters: CEKF's, with "tolerance" 1e-7 by default (tol_dyn of the toolbox class);
/// "riccati_substeps" must be 1 (the trapezoidal step replaces the explicit one). Demo tuning:
/// the table's "CEKF_TR" entry (configs/tuning/reference-demo.json).
#include "cekf.hpp"

namespace mbobs::filters {

class CekfTr final : public Cekf {
public:
  std::string name() const override { return "CEKF_TR"; }
  void initialize(const FilterSetup& setup) override;

protected:
  CekfOptions defaultOptions() const override;
  ParameterList declaredParameters() const override;
  void refreshNewton(int iteration, int k, double tNext) override;
  const Eigen::MatrixXd& newtonSensorJacobian(bool current) override;

private:
  /// out = F P + P Fᵀ + Qc − P Hᵀ Rn⁻¹ H P (k rows of HaPrev_).
  void riccatiDerivative(const Eigen::MatrixXd& P, int k, Eigen::MatrixXd& out);

  Eigen::MatrixXd HaPrev_, PdotNext_, HPprev_, WHP_;
};

}  // namespace mbobs::filters

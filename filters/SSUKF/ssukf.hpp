#pragma once
/// SSUKF: the sigma-point filter of sigma_point_filter.hpp (UKF's steps, means and checks) with
/// the scaled spherical simplex set (Julier, "The spherical simplex unscented transformation",
/// ACC 2003; SphericalSimplexSigmaPoints): L + 2 points instead of UKF's 2L + 1, the same
/// second-order accuracy of the mean and covariance. Named beside the UKF in Sanjurjo et al.,
/// "Accuracy and efficiency comparison of various nonlinear Kalman filters applied to multibody
/// models", Nonlinear Dyn. 88 (2017). Each point has its own stepper and kinematics workspace,
/// so the points can be stepped on several threads with the same result at any thread count.
///
/// Parameters: UKF's (docs/filters.md) without "kappa", and
///   "alpha" (1e-3, > 0), "beta" (2)        the scaling of the set (as UKF's α, β);
///   "central_weight" (0, in [0, 1))        W₀ of the unscaled set;
///   "threads" (1, 1 … 64)                   threads that step the points (the caller's included).
#include "sigma_point_filter.hpp"

namespace mbobs::filters {

/// SSUKF's options: the shared ones and the set's, read strictly and checked in one place.
struct SsukfOptions {
  SigmaPointOptions common;
  double alpha = 1e-3, beta = 2.0, centralWeight = 0.0;
  int threads = 1;
  static constexpr int kMaxThreads = 64;
  static SsukfOptions read(const nlohmann::json& parameters, const std::string& location,
                           const NoiseParameters& noiseDefaults);
  nlohmann::json resolved() const;
};

class Ssukf final : public SigmaPointFilter {
public:
  std::string name() const override { return "SSUKF"; }
  /// The noise keys this filter reads (mbobs tune).
  std::vector<TunableParameter> tunableParameters() const override { return NoiseParameters::tunable(NoiseParameters::dofStateKeys()); }

private:
  Configuration configure(const FilterSetup& setup) override;
};

}  // namespace mbobs::filters

// The filters that solve their own constraint problems (CEKF, CEKF_TR, SCKF, DIEKFpm, DIEKFacc,
// BatchMRF, DEKFprojections) on a model with a driving constraint Φ(q) = b(t): the bead on a rod
// rotating at ω (support/bead_on_rotating_rod.hpp), whose distance along the rod is analytic,
// s(t) = s₀ cosh(ω t). Encoders read the bead's x = s cos ωt and y = s sin ωt; the filter starts
// 0.1 m off. Each filter must track s against the analytic motion and keep |Φ(q) − b(t)| small. The
// RMSE bound is one that a filter blind to b(t) misses: the same filter on a model whose rod is not
// driven (ω = 0, so b ≡ 0: what dropping b(t) from the constraint problems amounts to) is checked
// to fail it.
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "mbobs/batch_estimator.hpp"
#include "mbobs/estimation.hpp"
#include "support/bead_on_rotating_rod.hpp"

#if defined(HAVE_MBOBS_SENSOR_ENCODER) && defined(HAVE_MBOBS_FILTER_CEKF) && defined(HAVE_MBOBS_FILTER_SCKF) && \
    defined(HAVE_MBOBS_FILTER_DIEKFPM) && defined(HAVE_MBOBS_FILTER_DIEKFACC) &&                         \
    defined(HAVE_MBOBS_FILTER_BATCHMRF) && defined(HAVE_MBOBS_FILTER_DEKFPROJECTIONS) &&                 \
    defined(HAVE_MBOBS_FILTER_CEKF_TR)
#include "batch_mrf.hpp"
#include "cekf.hpp"
#include "cekf_tr.hpp"
#include "dekf_projections.hpp"
#include "diekf_acc.hpp"
#include "diekf_pm.hpp"
#include "encoder.hpp"
#include "sckf.hpp"

namespace {

constexpr double kOmega = 2.0;          // rad/s, the rod's rate
constexpr double kS0 = 0.5;             // m, the truth's start
constexpr double kFilterS0 = 0.6;       // m, the filter's start
constexpr double kSigma = 0.01;         // m, the encoders' σ
constexpr double kDt = 5e-3, kDuration = 1.0;
constexpr double kRmseBound = 0.02;     // m on s, twice σ

struct BeadRun {
  double rmse = 0.0;             // of s against s₀ cosh(ωt), steps 1..N
  double maxResidual = 0.0;      // max over steps of ‖Φ(q) − b(t)‖∞ at the estimate's t
  double maxVelocityResidual = 0.0;  // of ‖Φq q̇ − ḃ(t)‖∞
  bool finite = true;
};

// The filter `make` builds, on a filter model driven at `filterOmega`, against the truth driven at
// kOmega: readings x, y of the analytic motion with noise of σ (fixed seed).
BeadRun runOnBead(const std::function<std::unique_ptr<mbobs::Filter>()>& make, const nlohmann::json& parameters,
                  double filterOmega) {
  const mbobs_test::BeadOnRotatingRod truth(kOmega, kS0), model(filterOmega, kFilterS0);
  mbobs::SensorSet sensors;
  sensors.add(std::make_unique<mbobs::sensors::Encoder>(model, nlohmann::json{{"attach", "x"}, {"sigma", kSigma}}));
  sensors.add(std::make_unique<mbobs::sensors::Encoder>(model, nlohmann::json{{"attach", "y"}, {"sigma", kSigma}}));
  const auto steps = static_cast<int>(std::lround(kDuration / kDt));
  std::mt19937_64 random(24);
  std::normal_distribution<double> noise(0.0, kSigma);
  std::vector<mbobs::Measurement> readings;
  for (int i = 1; i <= steps; ++i) {
    const double t = i * kDt, s = truth.distance(t);
    mbobs::Measurement m(2);
    m.values << s * std::cos(kOmega * t) + noise(random), s * std::sin(kOmega * t) + noise(random);
    m.available.setConstant(true);
    readings.push_back(m);
  }
  auto filter = make();
  filter->initialize(mbobs::makeFilterSetup(model, sensors, Eigen::VectorXd::Ones(2), kDt, parameters));
  if (auto* batch = dynamic_cast<mbobs::BatchEstimator*>(filter.get())) batch->estimateAll(readings);
  BeadRun run;
  Eigen::VectorXd phi(3), b(3), bDot(3), bDdot(3), velocity(3);
  Eigen::MatrixXd phiq(3, 4);
  double squared = 0.0;
  for (int i = 1; i <= steps; ++i) {
    filter->step(readings[static_cast<std::size_t>(i - 1)]);
    const auto& e = filter->estimate();
    if (!e.q.allFinite() || !e.qp.allFinite()) {
      run.finite = false;
      run.rmse = std::numeric_limits<double>::infinity();
      return run;
    }
    CHECK(e.t == Approx(i * kDt).epsilon(0).margin(1e-12));
    squared += std::pow(e.q[3] - truth.distance(i * kDt), 2);
    model.constraints(e.q, phi);
    model.constraintJacobian(e.q, phiq);
    model.drivingTerms(e.t, b, bDot, bDdot);
    velocity.noalias() = phiq * e.qp;
    run.maxResidual = std::max(run.maxResidual, (phi - b).lpNorm<Eigen::Infinity>());
    run.maxVelocityResidual = std::max(run.maxVelocityResidual, (velocity - bDot).lpNorm<Eigen::Infinity>());
  }
  run.rmse = std::sqrt(squared / steps);
  return run;
}

// The analytic motion, driven rod and blind filter; `residual` bounds |Φ − b|, `velocityResidual`
// |Φq q̇ − ḃ| (the full-state filters enforce them to their constraint tolerance only).
void checkTracks(const std::string& label, const std::function<std::unique_ptr<mbobs::Filter>()>& make,
                 const nlohmann::json& parameters, double residual, double velocityResidual) {
  const auto driven = runOnBead(make, parameters, kOmega);
  const auto blind = runOnBead(make, parameters, 0.0);
  WARN(label << " on the bead on a rotating rod: RMSE s " << driven.rmse << " m (bound " << kRmseBound
             << "), max |Φ − b| " << driven.maxResidual << ", max |Φq q̇ − ḃ| " << driven.maxVelocityResidual
             << "; blind to b(t): RMSE s " << blind.rmse << " m");
  CHECK(driven.finite);
  CHECK(driven.rmse < kRmseBound);
  CHECK(driven.maxResidual < residual);
  CHECK(driven.maxVelocityResidual < velocityResidual);
  CHECK(blind.rmse > kRmseBound);
}

// The noise of the bead runs: s starts 0.1 m off, the model is exact otherwise.
const nlohmann::json kNoise{{"init_var_z", 0.01}, {"init_var_zp", 0.01}, {"init_var_zpp", 1.0},
                            {"transition_noise_z", 0.0}, {"transition_noise_zp", 0.0},
                            {"transition_noise_zpp", 1.0}};

nlohmann::json withKeys(nlohmann::json base, const nlohmann::json& extra) {
  for (const auto& [key, value] : extra.items()) base[key] = value;
  return base;
}

}  // namespace

TEST_CASE("driving constraints: CEKF and CEKF_TR track the bead on a rotating rod", "[filters][driving][CEKF]") {
  // The explicit-Euler Riccati step needs Δt·P·σ⁻² ≲ 2 (cekf.hpp): 0.1 m² splits it in 10 substeps.
  checkTracks("CEKF", [] { return std::make_unique<mbobs::filters::Cekf>(); },
              withKeys(kNoise, {{"init_var_z", 0.1}, {"init_var_zp", 0.1}, {"transition_noise_zpp", 10.0},
                                {"riccati_substeps", 10}}),
              1e-10, 1e-10);
  checkTracks("CEKF_TR", [] { return std::make_unique<mbobs::filters::CekfTr>(); },
              withKeys(kNoise, {{"transition_noise_zpp", 10.0}}), 1e-10, 1e-10);
}

TEST_CASE("driving constraints: SCKF and DIEKFpm track the bead on a rotating rod", "[filters][driving][SCKF][DIEKFpm]") {
  // SCKF ends a step with ‖[Φ − b; Φq q̇ − ḃ]‖₂ ≤ constraint_tolerance (1e-3).
  checkTracks("SCKF", [] { return std::make_unique<mbobs::filters::Sckf>(); }, kNoise, 1e-3, 1e-3);
  // DIEKFpm applies one more update after ‖c‖ first drops below the tolerance, with the constraint
  // variance p·e^(−k) of that iteration (as the reference): at 1e-3 the first iterate already meets
  // it and the update with p·e^(−1) (σ 0.019) leaves the bead up to 0.024 m off the rod. A tight
  // tolerance makes the iteration go on until the constraints are met.
  checkTracks("DIEKFpm", [] { return std::make_unique<mbobs::filters::DiekfPm>(); },
              withKeys(kNoise, {{"constraint_tolerance", 1e-7}}), 1e-6, 1e-6);
}

TEST_CASE("driving constraints: DIEKFacc, BatchMRF and DEKFprojections track the bead on a rotating rod",
          "[filters][driving][DIEKFacc][BatchMRF][DEKFprojections]") {
  checkTracks("DIEKFacc", [] { return std::make_unique<mbobs::filters::DiekfAcc>(); }, kNoise, 1e-10, 1e-10);
  checkTracks("BatchMRF", [] { return std::make_unique<mbobs::filters::BatchMrf>(); },
              {{"sigma_acceleration", 0.1}, {"sigma_position", 1e-4}, {"sigma_velocity", 1e-3},
               {"sigma_initial_position", 0.1}},
              1e-10, 1e-10);
  checkTracks("DEKFprojections", [] { return std::make_unique<mbobs::filters::DekfProjections>(); },
              withKeys(kNoise, {{"transition_noise_z", 1e-4}, {"transition_noise_zp", 1e-2}}), 1e-5, 1e-8);
}
#endif

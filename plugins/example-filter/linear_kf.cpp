// exampleKF: the smallest useful filter plugin. A linear Kalman filter on the DOFs with a
// constant-velocity model, x = [z; ż], F = [I Δt·I; 0 I], white-acceleration plant noise
// (Van Loan, PSD "acceleration_psd"); readings enter through the sensors linearised in the
// independent coordinates; the dependent coordinates follow from the position and velocity
// problems. It ignores the model's dynamics on purpose: it shows the plugin API, not a good
// observer. mbobs::FilterBase keeps what every filter has (model, sensors, Δt, estimate,
// covariance, layout, resolved parameters, health) and answers the Filter accessors from it;
// mbobs::vanLoanPlantNoise builds the plant noise.
#include <cmath>
#include <memory>

#include <Eigen/Cholesky>
#include <nlohmann/json.hpp>

#include "mbobs/export_plugin.hpp"
#include "mbobs/filter_base.hpp"
#include "mbobs/json_reader.hpp"
#include "mbobs/kinematic_derivatives.hpp"
#include "mbobs/plant_noise.hpp"

namespace {

// Every parameter, declared once: the reader checks each read against this table, and the
// descriptor hands it to `mbobs plugins --describe` and `mbobs schema`.
constexpr mbobs::ParameterDeclaration kParameters[] = {
    {"acceleration_psd", mbobs::ParameterType::positive, "[z]^2/s^3", "1.0", "",
     "PSD of the white acceleration noise of the constant-velocity model"},
    {"initial_variance", mbobs::ParameterType::positive, "[z]^2 and [z]^2/s^2", "0.01", "",
     "initial variance (P0) of every DOF's position and velocity"},
};

// The options: a struct with the defaults, read strictly (unknown keys refused), written back.
struct Options {
  double accelerationPsd = 1.0;   // "acceleration_psd", > 0
  double initialVariance = 1e-2;  // "initial_variance", > 0
  static Options read(const nlohmann::json& parameters, const std::string& location) {
    mbobs::JsonReader reader(parameters, location);
    reader.declare(kParameters);
    Options o;
    o.accelerationPsd = reader.positiveNumber("acceleration_psd", o.accelerationPsd);
    o.initialVariance = reader.positiveNumber("initial_variance", o.initialVariance);
    reader.finish();
    return o;
  }
  nlohmann::json resolved() const {
    return {{"acceleration_psd", accelerationPsd}, {"initial_variance", initialVariance}};
  }
};

class LinearKf final : public mbobs::FilterBase {
public:
  std::string name() const override { return "exampleKF"; }

  void initialize(const mbobs::FilterSetup& setup) override {
    begin(setup);  // model_, sensors_, dt_, state_ (the initial estimate), health_ cleared
    const auto options = Options::read(setup.parameters, parametersLocation());
    resolved_ = options.resolved();
    const int f = model_->dofCount(), n = model_->coordinateCount(), p = sensors_->dimension();
    layout_ = mbobs::dofStateLayout(f);  // [z; ż]
    kinematics_ = std::make_unique<mbobs::KinematicDerivatives>(*model_);
    P_ = options.initialVariance * Eigen::MatrixXd::Identity(2 * f, 2 * f);
    F_ = Eigen::MatrixXd::Identity(2 * f, 2 * f);
    F_.topRightCorner(f, f).diagonal().setConstant(dt_);
    Q_ = mbobs::vanLoanPlantNoise(f, 0.0, options.accelerationPsd, dt_);
    variance_ = setup.measurementStd.array().square();
    x_.resize(2 * f);
    H_.resize(p, 2 * f);
    hq_.resize(p, n);
    hqp_.resize(p, n);
    hqpp_.resize(p, n);
    hzpp_.resize(p, f);
    y_.resize(p);
  }

  void step(const mbobs::Measurement& measurement) override {
    const auto& ind = model_->independentIndices();
    const int f = model_->dofCount();
    x_ << state_.q(ind), state_.qp(ind);
    x_ = F_ * x_;
    state_.t += dt_;
    P_ = F_ * P_ * F_.transpose() + Q_;
    moveTo(x_);
    if (measurement.any()) {
      sensors_->measure(state_.q, state_.qp, state_.qpp, y_);
      sensors_->jacobians(state_.q, state_.qp, state_.qpp, hq_, hqp_, hqpp_);
      kinematics_->compute(state_.q, state_.qp, state_.qpp);
      kinematics_->independentJacobians(hq_, hqp_, hqpp_, H_.leftCols(f), H_.rightCols(f), hzpp_);
      // Use only the channels that have a finite reading at this step (this example allocates).
      // What it skips or cannot do is counted in health_, which the runner reports per run.
      std::vector<int> rows;
      for (int c = 0; c < measurement.values.size(); ++c) {
        if (!measurement.available[c]) continue;
        if (std::isfinite(measurement.values[c])) rows.push_back(c);
        else ++health_.skippedNonFinite;
      }
      if (rows.empty()) return;
      const Eigen::MatrixXd H = H_(rows, Eigen::all);
      const Eigen::VectorXd innovation = measurement.values(rows) - y_(rows);
      Eigen::MatrixXd S = H * P_ * H.transpose();
      S.diagonal() += variance_(rows);
      const Eigen::LLT<Eigen::MatrixXd> llt(S);
      if (llt.info() != Eigen::Success) {  // S not positive definite: keep the prediction
        ++health_.notPositiveDefinite;
        return;
      }
      ++health_.updates;
      const Eigen::MatrixXd gainT = llt.solve(H * P_);  // Kᵀ = S⁻¹ H P
      x_ += gainT.transpose() * innovation;
      P_ -= gainT.transpose() * H * P_;
      P_ = 0.5 * (P_ + P_.transpose()).eval();
      moveTo(x_);
    }
  }

private:
  // Put the DOFs at x and make the rest of the state consistent (no dynamics: q̈ has z̈ = 0).
  void moveTo(const Eigen::VectorXd& x) {
    const auto& ind = model_->independentIndices();
    const int f = model_->dofCount();
    state_.q(ind) = x.head(f);
    auto& kinematics = kinematics_->kinematics();
    kinematics.solvePosition(state_.q);
    kinematics.solveVelocity(x.tail(f), state_.qp);
    kinematics.solveAcceleration(state_.qp, Eigen::VectorXd::Zero(f), state_.qpp);
  }

  std::unique_ptr<mbobs::KinematicDerivatives> kinematics_;
  Eigen::MatrixXd F_, Q_, H_, hq_, hqp_, hqpp_, hzpp_;
  Eigen::VectorXd variance_, x_, y_;
};

std::unique_ptr<mbobs::Filter> create() { return std::make_unique<LinearKf>(); }

const mbobs::PluginDescriptor* describe() {
  static const mbobs::PluginDescriptor descriptor{
      mbobs::kPluginAbiVersion, mbobs::PluginKind::filter, "exampleKF", "1.0.0",
      "Example out-of-tree plugin: linear constant-velocity KF on the DOFs", nullptr, nullptr,
      &create, kParameters};
  return &descriptor;
}

}  // namespace

MBOBS_EXPORT_PLUGIN(describe)

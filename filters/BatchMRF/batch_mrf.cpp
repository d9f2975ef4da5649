#include "batch_mrf.hpp"

#include <cmath>
#include <string>

#include <Eigen/LU>
#include <nlohmann/json.hpp>

#include "mbobs/error.hpp"
#include "mbobs/estimation.hpp"
#include "batch_mrf_parameters.hpp"
#include "mbobs/json_reader.hpp"
#include "choice.hpp"
#include "dekf.hpp"
#include "kalman_update.hpp"
#include "positive_integer.hpp"

namespace mbobs::filters {

namespace {
const Names<bool> kInitialGuess{{"DEKF", false}, {"uncorrected", true}};
}  // namespace

BatchMrfOptions BatchMrfOptions::read(const nlohmann::json& parameters, const std::string& location) {
  JsonReader reader(parameters, location);
  reader.declare(kBatchMrfParameters);
  BatchMrfOptions o;
  o.sigmaAcceleration = reader.positiveNumber("sigma_acceleration", o.sigmaAcceleration);
  o.sigmaPosition = reader.positiveNumber("sigma_position", o.sigmaPosition);
  o.sigmaVelocity = reader.positiveNumber("sigma_velocity", o.sigmaVelocity);
  o.sigmaInitialPosition = reader.positiveNumber("sigma_initial_position", o.sigmaInitialPosition);
  o.maxIterations = positiveInteger(reader, "max_iterations", o.maxIterations);
  o.tolerance = reader.positiveNumber("tolerance", o.tolerance);
  o.initialDamping = reader.nonNegativeNumber("initial_damping", o.initialDamping);
  o.dampingFactor = reader.positiveNumber("damping_factor", o.dampingFactor);
  const std::string start = reader.string("initial_guess", "DEKF");
  reader.finish();
  o.uncorrectedStart = chosen(reader, "initial_guess", start, kInitialGuess);
  return o;
}

nlohmann::json BatchMrfOptions::resolved() const {
  return {{"sigma_acceleration", sigmaAcceleration}, {"sigma_position", sigmaPosition},
          {"sigma_velocity", sigmaVelocity},         {"sigma_initial_position", sigmaInitialPosition},
          {"max_iterations", maxIterations},         {"tolerance", tolerance},
          {"initial_damping", initialDamping},       {"damping_factor", dampingFactor},
          {"initial_guess", nameOf(uncorrectedStart, kInitialGuess)}};
}

void BatchMrf::initialize(const FilterSetup& setup) {
  refuseGates(setup);
  begin(setup);
  options_ = BatchMrfOptions::read(setup.parameters, parametersLocation());
  setup_ = setup;
  resolved_ = options_.resolved();
  requireStdPerChannel(setup);
  const int n = model_->coordinateCount();
  const int f = model_->dofCount();
  const int p = sensors_->dimension();
  layout_ = dofStateLayout(f, true);
  accelerations_ = makeMatrixR(*model_);
  derivatives_ = std::make_unique<KinematicDerivatives>(*model_);
  initialTime_ = state_.t;
  zInit_.resize(f);
  const auto& ind = model_->independentIndices();
  for (int i = 0; i < f; ++i) zInit_[i] = state_.q[ind[static_cast<std::size_t>(i)]];
  variance_ = setup.measurementStd.array().square();
  predicted_.resize(p);
  innovation_.resize(p);
  qppModel_.resize(n);
  for (auto* m : {&hq_, &hqp_, &hqpp_}) m->resize(p, n);
  for (auto* m : {&hz_, &hzp_, &hzpp_}) m->resize(p, f);
  P_ = Eigen::MatrixXd::Zero(3 * f, 3 * f);
  states_.clear();
  blocks_.clear();
  analysed_ = false;
  replayed_ = 0;
  iterations_ = 0;
  cost_ = 0.0;
}

Eigen::VectorXd BatchMrf::initialGuess(const std::vector<Measurement>& readings) {
  const std::size_t steps = readings.size();
  State s = state_;
  states_.assign(steps + 1, s);
  if (options_.uncorrectedStart) {
    auto stepper = makeGroundTruthStepper(*model_, "matrixr");
    for (std::size_t t = 1; t <= steps; ++t) {
      stepper->step(s, dt_);
      states_[t] = s;
    }
  } else {
    Dekf dekf;
    FilterSetup setup = setup_;
    setup.parameters = nlohmann::json::object();
    dekf.initialize(setup);
    for (std::size_t t = 1; t <= steps; ++t) {
      dekf.step(readings[t - 1]);
      states_[t] = dekf.estimate();
    }
  }
  return nodeVector();
}

Eigen::VectorXd BatchMrf::nodeVector() const {
  const int f = model_->dofCount();
  const auto& ind = model_->independentIndices();
  Eigen::VectorXd x(static_cast<Eigen::Index>(3 * f * states_.size()));
  for (std::size_t t = 0; t < states_.size(); ++t) {
    const auto base = static_cast<Eigen::Index>(3 * f * t);
    for (int i = 0; i < f; ++i) {
      const auto c = ind[static_cast<std::size_t>(i)];
      x[base + i] = states_[t].q[c];
      x[base + f + i] = states_[t].qp[c];
      x[base + 2 * f + i] = states_[t].qpp[c];
    }
  }
  return x;
}

void BatchMrf::nodeState(const Eigen::VectorXd& x, std::size_t t) {
  const int f = model_->dofCount();
  const auto& ind = model_->independentIndices();
  auto& s = states_[t];
  const auto base = static_cast<Eigen::Index>(3 * f * t);
  for (int i = 0; i < f; ++i) s.q[ind[static_cast<std::size_t>(i)]] = x[base + i];
  s.t = initialTime_ + static_cast<double>(t) * dt_;
  auto& kinematics = derivatives_->kinematics();
  kinematics.setTime(s.t);  // the node's Φ(q) = b(t), Φq q̇ = ḃ, Φq q̈ = b̈ − Φ̇q q̇
  if (!kinematics.solvePosition(s.q).converged)
    throw NumericalError("filter 'BatchMRF': the position problem did not converge at step " + std::to_string(t));
  kinematics.solveVelocity(x.segment(base + f, f), s.qp);
  kinematics.solveAcceleration(s.qp, x.segment(base + 2 * f, f), s.qpp);
}

double BatchMrf::linearise(const Eigen::VectorXd& x, const std::vector<Measurement>& readings) {
  const int f = model_->dofCount();
  const auto& ind = model_->independentIndices();
  const std::size_t N = readings.size();
  const auto width = static_cast<Eigen::Index>(3 * f);
  std::vector<Eigen::Triplet<double>> triplets;
  std::vector<double> r, w;
  auto row = [&](double residual, double weight) {
    r.push_back(residual);
    w.push_back(weight);
    return static_cast<int>(r.size()) - 1;
  };
  const double wa = 1.0 / (options_.sigmaAcceleration * options_.sigmaAcceleration);
  const double wp = 1.0 / (options_.sigmaPosition * options_.sigmaPosition);
  const double wv = 1.0 / (options_.sigmaVelocity * options_.sigmaVelocity);
  const double w0 = 1.0 / (options_.sigmaInitialPosition * options_.sigmaInitialPosition);
  for (std::size_t t = 0; t <= N; ++t) {
    const auto base = static_cast<Eigen::Index>(t) * width;
    nodeState(x, t);
    const auto& s = states_[t];
    // Readings at step t ≥ 1: h − y.
    if (t > 0 && readings[t - 1].any()) {
      const auto& m = readings[t - 1];
      derivatives_->compute(s.q, s.qp, s.qpp, s.t);
      sensors_->measure(s.q, s.qp, s.qpp, predicted_);
      sensors_->jacobians(s.q, s.qp, s.qpp, hq_, hqp_, hqpp_);
      derivatives_->independentJacobians(hq_, hqp_, hqpp_, hz_, hzp_, hzpp_);
      sensors_->innovation(m.values, predicted_, innovation_);
      for (Eigen::Index c = 0; c < m.values.size(); ++c) {
        if (!m.available[c] || !std::isfinite(innovation_[c])) continue;
        const int k = row(-innovation_[c], 1.0 / variance_[c]);
        for (int i = 0; i < f; ++i) {
          triplets.emplace_back(k, base + i, hz_(c, i));
          triplets.emplace_back(k, base + f + i, hzp_(c, i));
          triplets.emplace_back(k, base + 2 * f + i, hzpp_(c, i));
        }
      }
    }
    // Dynamics: z̈ − z̈_model, Jacobian the identity on z̈ (the model term is not differentiated).
    accelerations_->accelerations(s.q, s.qp, s.t, qppModel_);
    for (int i = 0; i < f; ++i) {
      const int k = row(x[base + 2 * f + i] - qppModel_[ind[static_cast<std::size_t>(i)]], wa);
      triplets.emplace_back(k, base + 2 * f + i, 1.0);
    }
    if (t == 0)
      for (int i = 0; i < f; ++i) triplets.emplace_back(row(x[i] - zInit_[i], w0), i, 1.0);
    if (t == N) continue;
    // Trapezoidal integration to t + 1, for z (from ż) and ż (from z̈).
    const auto next = base + width;
    for (int level = 0; level < 2; ++level) {
      const double weight = level == 0 ? wp : wv;
      for (int i = 0; i < f; ++i) {
        const auto a = level * f + i, b = (level + 1) * f + i;
        const int k = row(x[next + a] - x[base + a] - 0.5 * dt_ * (x[base + b] + x[next + b]), weight);
        triplets.emplace_back(k, base + a, -1.0);
        triplets.emplace_back(k, next + a, 1.0);
        triplets.emplace_back(k, base + b, -0.5 * dt_);
        triplets.emplace_back(k, next + b, -0.5 * dt_);
      }
    }
  }
  r_ = Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
  w_ = Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
  J_.resize(r_.size(), x.size());
  J_.setFromTriplets(triplets.begin(), triplets.end());
  const Eigen::SparseMatrix<double> WJ = w_.asDiagonal() * J_;
  H_ = J_.transpose() * WJ;
  g_ = WJ.transpose() * r_;
  return 0.5 * r_.dot(w_.cwiseProduct(r_));
}

void BatchMrf::solveNormalEquations(double lambda, Eigen::VectorXd& dx) {
  Eigen::SparseMatrix<double> damped = H_;
  for (Eigen::Index i = 0; i < damped.rows(); ++i) damped.coeffRef(i, i) += lambda;
  if (!analysed_) {
    ldlt_.analyzePattern(damped);
    analysed_ = true;
  }
  ldlt_.factorize(damped);
  if (ldlt_.info() != Eigen::Success)
    throw NumericalError("filter 'BatchMRF': the normal equations are not positive definite");
  dx = -ldlt_.solve(g_);
}

void BatchMrf::covarianceBlocks() {
  const int f = model_->dofCount();
  const Eigen::Index s = 3 * f;
  const std::size_t nodes = states_.size();
  // Block LDLᵀ of the block-tridiagonal JᵀLJ, then the diagonal blocks of its inverse.
  std::vector<Eigen::MatrixXd> Dinv(nodes), B(nodes);
  for (std::size_t t = 0; t < nodes; ++t) {
    const auto at = static_cast<Eigen::Index>(t) * s;
    Eigen::MatrixXd D = Eigen::MatrixXd(H_.block(at, at, s, s));
    if (t > 0) D -= B[t - 1].transpose() * Dinv[t - 1] * B[t - 1];
    Dinv[t] = D.inverse();
    if (t + 1 < nodes) B[t] = Eigen::MatrixXd(H_.block(at, at + s, s, s));
  }
  blocks_.assign(nodes, Eigen::MatrixXd());
  blocks_[nodes - 1] = Dinv[nodes - 1];
  for (std::size_t t = nodes - 1; t-- > 0;) {
    const Eigen::MatrixXd DB = Dinv[t] * B[t];
    blocks_[t] = Dinv[t] + DB * blocks_[t + 1] * DB.transpose();
  }
}

void BatchMrf::estimateAll(const std::vector<Measurement>& readings) {
  Eigen::VectorXd x = initialGuess(readings), dx;
  if (!x.allFinite()) throw NumericalError("filter 'BatchMRF': the initial guess (initial_guess) is not finite");
  analysed_ = false;
  double lambda = options_.initialDamping;
  bool converged = false;
  iterations_ = 0;
  while (iterations_ < options_.maxIterations && !converged) {
    ++iterations_;
    linearise(x, readings);
    solveNormalEquations(lambda, dx);
    x += dx;
    lambda *= options_.dampingFactor;
    converged = dx.norm() / static_cast<double>(x.size()) <= options_.tolerance;
  }
  if (!converged) ++health_.nonConvergedIterations;
  cost_ = linearise(x, readings);  // the states and JᵀLJ at the estimate
  if (!x.allFinite()) throw NumericalError("filter 'BatchMRF': the estimate became non-finite");
  covarianceBlocks();
  for (const auto& m : readings)
    if (m.any()) ++health_.updates;
  replayed_ = 0;
  state_ = states_[0];
  scratch_.resizeLike(P_);
}

void BatchMrf::step(const Measurement& /*measurement*/) {
  if (replayed_ + 1 >= states_.size())
    throw NumericalError("filter 'BatchMRF': step() beyond the estimated run (estimateAll first)");
  ++replayed_;
  state_ = states_[replayed_];
  P_ = blocks_[replayed_];
  if (!isPositiveDefinite(P_, scratch_)) ++health_.notPositiveDefinite;
}

}  // namespace mbobs::filters

#include "mbobs/estimation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "mbobs/batch_estimator.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/random.hpp"

namespace mbobs {

std::unique_ptr<TimeStepper> makeGroundTruthStepper(const Model& model, const std::string& formulation) {
  if (formulation == "ali3p" || formulation == "ali3p-dense" || formulation == "ali3p-sparse") {
    Ali3pOptions options;
    options.startFromGivenAcceleration = true;
    options.linearSolver = formulation == "ali3p-dense"    ? LinearSolverChoice::dense
                           : formulation == "ali3p-sparse" ? LinearSolverChoice::sparse
                                                           : LinearSolverChoice::automatic;
    return makeAli3p(model, options);
  }
  return makeFormulation(model, formulation);
}

GroundTruth simulateGroundTruth(const Model& truthModel, const Model& filterModel,
                                double duration, double dt, const std::string& formulation) {
  GroundTruth out;
  out.dt = dt;
  // By position, not by address: the same model may be passed as both (no model error).
  out.truth = simulateAsGroundTruth(truthModel, duration, dt, formulation);
  out.uncorrected = simulateAsGroundTruth(filterModel, duration, dt, formulation);
  return out;
}

Trajectory simulateAsGroundTruth(const Model& model, double duration, double dt, const std::string& formulation) {
  Kinematics kinematics(model);
  const State initial = initialState(model, kinematics);
  auto stepper = makeGroundTruthStepper(model, formulation);
  return simulate(model, *stepper, initial, duration, dt);
}

std::vector<Measurement> synthesizeMeasurements(const SensorSet& sensors,
                                                const GroundTruth& groundTruth,
                                                std::uint64_t seed) {
  RandomGenerator random(seed);
  const Eigen::Index steps = groundTruth.steps();
  const int channels = sensors.dimension();
  const Eigen::VectorXd sigma = sensors.noiseStd();
  std::vector<double> lastReading(sensors.size(), 0.0);
  std::vector<Measurement> out(static_cast<std::size_t>(steps), Measurement(channels));
  Eigen::VectorXd noise(channels);
  const auto& truth = groundTruth.truth;
  for (Eigen::Index i = 1; i <= steps; ++i) {
    auto& measurement = out[static_cast<std::size_t>(i - 1)];
    for (int c = 0; c < channels; ++c) noise[c] = random.normal();
    const double t = truth.t[static_cast<std::size_t>(i)];
    const Eigen::VectorXd q = truth.q.row(i).transpose();
    const Eigen::VectorXd qp = truth.qp.row(i).transpose();
    const Eigen::VectorXd qpp = truth.qpp.row(i).transpose();
    for (std::size_t k = 0; k < sensors.size(); ++k) {
      const double period = sensors[k].samplePeriod();
      const bool reads = period <= 0.0 || t + 1e-6 * period >= lastReading[k] + period;
      const int offset = sensors.offset(k);
      const int dimension = sensors[k].dimension();
      if (!reads) continue;
      // The sampling clock keeps running through an outage: readings resume on the same grid.
      lastReading[k] = t;
      if (!sensors[k].readsAt(t)) continue;
      sensors[k].measure(q, qp, qpp, measurement.values.segment(offset, dimension));
      measurement.values.segment(offset, dimension) +=
          sigma.segment(offset, dimension).cwiseProduct(noise.segment(offset, dimension));
      measurement.available.segment(offset, dimension).setConstant(true);
      sensors[k].finishReading(measurement.values.segment(offset, dimension),
                               measurement.available.segment(offset, dimension));
    }
  }
  return out;
}

FilterSetup makeFilterSetup(const Model& filterModel, const SensorSet& filterSensors,
                            const Eigen::VectorXd& stdScale, double dt,
                            const nlohmann::json& parameters) {
  if (stdScale.size() != filterSensors.dimension())
    throw InputError("the filter noise scale has " + std::to_string(stdScale.size()) +
                     " entries for " + std::to_string(filterSensors.dimension()) + " channels");
  FilterSetup setup;
  setup.model = &filterModel;
  setup.sensors = &filterSensors;
  setup.measurementStd = filterSensors.noiseStd().cwiseProduct(stdScale);
  Kinematics kinematics(filterModel);
  setup.initial = initialState(filterModel, kinematics);
  setup.dt = dt;
  setup.parameters = parameters;
  return setup;
}

namespace {

DofErrors rmse(const Eigen::MatrixXd& q, const Eigen::MatrixXd& qp, const Eigen::MatrixXd& qpp,
               const Trajectory& truth, const std::vector<int>& dofs, Eigen::Index steps) {
  const auto f = static_cast<Eigen::Index>(dofs.size());
  DofErrors e{Eigen::VectorXd::Zero(f), Eigen::VectorXd::Zero(f), Eigen::VectorXd::Zero(f)};
  if (steps <= 0) return e;
  for (Eigen::Index j = 0; j < f; ++j) {
    const int c = dofs[static_cast<std::size_t>(j)];
    const auto rows = Eigen::seqN(1, steps);
    e.position[j] = std::sqrt((q(rows, c) - truth.q(rows, c)).squaredNorm() / static_cast<double>(steps));
    e.velocity[j] = std::sqrt((qp(rows, c) - truth.qp(rows, c)).squaredNorm() / static_cast<double>(steps));
    e.acceleration[j] =
        std::sqrt((qpp(rows, c) - truth.qpp(rows, c)).squaredNorm() / static_cast<double>(steps));
  }
  return e;
}

}  // namespace

EstimationResult runEstimation(const std::function<std::unique_ptr<Filter>()>& makeFilter,
                               const FilterSetup& setup, const GroundTruth& groundTruth,
                               const std::vector<Measurement>& measurements,
                               const EstimationOptions& options) {
  const Model& model = *setup.model;
  const auto& dofs = model.independentIndices();
  const Eigen::Index steps = groundTruth.steps();
  if (static_cast<Eigen::Index>(measurements.size()) != steps)
    throw InputError("estimation: " + std::to_string(measurements.size()) + " measurement steps for " +
                     std::to_string(steps) + " ground-truth steps");
  const int n = model.coordinateCount();
  const auto f = static_cast<Eigen::Index>(dofs.size());
  EstimationResult result;
  Eigen::MatrixXd q(steps + 1, n), qp(steps + 1, n), qpp(steps + 1, n);
  Eigen::MatrixXd positionStd = Eigen::MatrixXd::Constant(steps + 1, f, std::nan(""));
  Eigen::MatrixXd velocityStd = positionStd;
  Eigen::Index completed = steps;
  double neesSum = 0.0;
  double nisSum = 0.0, nisChannels = 0.0;
  Eigen::Index nisSteps = 0;
  std::vector<double> seconds;
  const int repetitions = std::max(1, options.timingRepetitions);
  for (int repetition = 0; repetition < repetitions; ++repetition) {
    const bool record = repetition == 0;
    auto filter = makeFilter();
    filter->initialize(setup);
    std::chrono::steady_clock::duration elapsed{};
    // A batch estimator (batch_estimator.hpp) estimates the whole run here; its steps replay.
    auto* batch = dynamic_cast<BatchEstimator*>(filter.get());
    if (batch) {
      const auto start = std::chrono::steady_clock::now();
      try {
        batch->estimateAll(measurements);
      } catch (const NumericalError& e) {
        if (record) {
          result.diverged = true;
          result.divergedAtStep = 1;
          result.message = e.what();
          completed = 0;
        }
      }
      elapsed += std::chrono::steady_clock::now() - start;
    }
    const auto layout = filter->layout();
    std::vector<int> covered;    // indices into P of the estimated quantities
    std::vector<int> quantity;   // 0 = z, 1 = ż, 2 = z̈, times f plus DOF
    for (int kind = 0; kind < 3; ++kind) {
      const auto& indices = kind == 0 ? layout.position : kind == 1 ? layout.velocity : layout.acceleration;
      for (std::size_t j = 0; j < indices.size(); ++j)
        if (indices[j] >= 0) {
          covered.push_back(indices[j]);
          quantity.push_back(kind * static_cast<int>(f) + static_cast<int>(j));
        }
    }
    const auto k = static_cast<Eigen::Index>(covered.size());
    Eigen::MatrixXd subCovariance(k, k);
    Eigen::VectorXd error(k);
    Eigen::LDLT<Eigen::MatrixXd> ldlt(k);
    if (record) {
      const auto& s = filter->estimate();
      q.row(0) = s.q.transpose();
      qp.row(0) = s.qp.transpose();
      qpp.row(0) = s.qpp.transpose();
      result.neesDimension = static_cast<int>(k);
    }
    for (Eigen::Index i = 1; i <= steps && !(batch && result.diverged); ++i) {
      const auto start = std::chrono::steady_clock::now();
      try {
        filter->step(measurements[static_cast<std::size_t>(i - 1)]);
      } catch (const NumericalError& e) {
        if (!batch) elapsed += std::chrono::steady_clock::now() - start;
        if (record) {
          result.diverged = true;
          result.divergedAtStep = i;
          result.message = e.what();
          completed = i - 1;
        }
        break;
      }
      if (!batch) elapsed += std::chrono::steady_clock::now() - start;
      if (!record) continue;
      const auto& s = filter->estimate();
      if (!s.q.allFinite() || !s.qp.allFinite() || !s.qpp.allFinite()) {
        result.diverged = true;
        result.divergedAtStep = i;
        result.message = "the estimate became non-finite at step " + std::to_string(i);
        completed = i - 1;
        break;
      }
      const auto& P = filter->covariance();
      if (!P.allFinite()) {
        result.diverged = true;
        result.divergedAtStep = i;
        result.message = "the filter's covariance became non-finite at step " + std::to_string(i);
        completed = i - 1;
        break;
      }
      q.row(i) = s.q.transpose();
      qp.row(i) = s.qp.transpose();
      qpp.row(i) = s.qpp.transpose();
      const double nis = filter->lastNis();
      if (std::isfinite(nis)) {
        nisSum += nis;
        nisChannels += static_cast<double>(filter->lastInnovation().size());
        ++nisSteps;
      }
      if (options.onRecordedStep) options.onRecordedStep(i, *filter);
      for (Eigen::Index j = 0; j < f; ++j) {
        const int zi = layout.position.size() > static_cast<std::size_t>(j) ? layout.position[static_cast<std::size_t>(j)] : -1;
        const int vi = layout.velocity.size() > static_cast<std::size_t>(j) ? layout.velocity[static_cast<std::size_t>(j)] : -1;
        if (zi >= 0) positionStd(i, j) = std::sqrt(std::max(0.0, P(zi, zi)));
        if (vi >= 0) velocityStd(i, j) = std::sqrt(std::max(0.0, P(vi, vi)));
      }
      if (k > 0) {
        for (Eigen::Index a = 0; a < k; ++a) {
          const int kind = quantity[static_cast<std::size_t>(a)] / static_cast<int>(f);
          const int c = dofs[static_cast<std::size_t>(quantity[static_cast<std::size_t>(a)] % f)];
          const auto& truthRows = kind == 0 ? groundTruth.truth.q : kind == 1 ? groundTruth.truth.qp : groundTruth.truth.qpp;
          const double estimate = kind == 0 ? s.q[c] : kind == 1 ? s.qp[c] : s.qpp[c];
          error[a] = truthRows(i, c) - estimate;
          for (Eigen::Index b = 0; b < k; ++b)
            subCovariance(a, b) = P(covered[static_cast<std::size_t>(a)], covered[static_cast<std::size_t>(b)]);
        }
        ldlt.compute(subCovariance);
        if (ldlt.info() == Eigen::Success) neesSum += error.dot(ldlt.solve(error));
      }
    }
    seconds.push_back(std::chrono::duration<double>(elapsed).count());
    if (record) result.health = filter->health();
    if (result.diverged) break;  // timing a diverged run means nothing
  }
  std::sort(seconds.begin(), seconds.end());
  const double median = seconds[seconds.size() / 2];
  result.microsecondsPerStep = steps > 0 ? 1e6 * median / static_cast<double>(steps) : 0.0;
  result.realTimeFactor = median > 0.0 ? static_cast<double>(steps) * setup.dt / median : 0.0;
  result.neesMean = completed > 0 ? neesSum / static_cast<double>(completed) : 0.0;
  if (nisSteps > 0) {
    result.nisMean = nisSum / static_cast<double>(nisSteps);
    result.nisChannelsMean = nisChannels / static_cast<double>(nisSteps);
  }
  const auto& truth = groundTruth.truth;
  result.filter = rmse(q, qp, qpp, truth, dofs, completed);
  result.uncorrected = rmse(groundTruth.uncorrected.q, groundTruth.uncorrected.qp,
                            groundTruth.uncorrected.qpp, truth, dofs, steps);
  if (options.keepHistory) {
    result.q = q.topRows(completed + 1);
    result.qp = qp.topRows(completed + 1);
    result.qpp = qpp.topRows(completed + 1);
    result.positionStd = positionStd.topRows(completed + 1);
    result.velocityStd = velocityStd.topRows(completed + 1);
  }
  return result;
}

}  // namespace mbobs

#include "sensor_test_support.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "fourbar.hpp"
#ifdef MBOBS_TEST_HAVE_FIVEBAR
#include "fivebar.hpp"
#endif

namespace sensor_test {

State stateAt(const mbobs::Model& model, const Eigen::VectorXd& z, const Eigen::VectorXd& zp,
              const Eigen::VectorXd& zpp, const Eigen::VectorXd& guess) {
  const auto& independent = model.independentIndices();
  const auto f = static_cast<Eigen::Index>(independent.size());
  mbobs::Kinematics kinematics(model);
  auto solveAt = [&](Eigen::VectorXd& q, const Eigen::VectorXd& dofs) {
    for (Eigen::Index i = 0; i < f; ++i) q[independent[static_cast<std::size_t>(i)]] = dofs[i];
    if (!kinematics.solvePosition(q).converged)
      throw std::runtime_error("position problem did not converge");
  };
  State s;
  if (guess.size()) {
    s.q = guess;
    solveAt(s.q, z);
  } else {
    // Continuation from the model's initial assembly in small steps of z, so that Newton stays
    // on that assembly branch (a single solve from far away may land on a mirror image, e.g. a
    // crank tip reflected about the crank-angle constraint's axis).
    s.q = model.initialPositionGuess();
    Eigen::VectorXd z0(f);
    for (Eigen::Index i = 0; i < f; ++i) z0[i] = s.q[independent[static_cast<std::size_t>(i)]];
    solveAt(s.q, z0);
    const int steps = 1 + static_cast<int>((z - z0).cwiseAbs().maxCoeff() / 0.02);
    for (int k = 1; k <= steps; ++k) solveAt(s.q, z0 + (z - z0) * (static_cast<double>(k) / steps));
  }
  s.qp.resize(model.coordinateCount());
  s.qpp.resize(model.coordinateCount());
  kinematics.solveVelocity(zp, s.qp);
  kinematics.solveAcceleration(s.qp, zpp, s.qpp);
  return s;
}

State randomState(const mbobs::Model& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const int f = model.dofCount();
  for (int attempt = 0; attempt < 100; ++attempt) {
    Eigen::VectorXd z(f), zp(f), zpp(f);
    for (int i = 0; i < f; ++i) {
      z[i] = angle(rng);
      zp[i] = 3.0 * unit(rng);
      zpp[i] = 10.0 * unit(rng);
    }
    try {
      return stateAt(model, z, zp, zpp);
    } catch (const std::exception&) {
      // Newton did not converge from the guess for this z: draw again.
    }
  }
  throw std::runtime_error("no consistent random state found");
}

double measure(const mbobs::Sensor& sensor, const State& s) {
  Eigen::VectorXd y(1);
  sensor.measure(s.q, s.qp, s.qpp, y);
  return y[0];
}

Jacobians analytic(const mbobs::Sensor& sensor, const State& s) {
  const auto n = s.q.size();
  Eigen::MatrixXd hq(1, n), hqp(1, n), hqpp(1, n);
  // Garbage first: the sensor must overwrite every entry.
  hq.setConstant(1234.5);
  hqp.setConstant(-987.25);
  hqpp.setConstant(42.0);
  sensor.jacobians(s.q, s.qp, s.qpp, hq, hqp, hqpp);
  return {hq.row(0), hqp.row(0), hqpp.row(0)};
}

Jacobians finiteDifferences(const mbobs::Sensor& sensor, const State& s, bool angular,
                            double step) {
  const auto n = s.q.size();
  Jacobians fd{Eigen::RowVectorXd(n), Eigen::RowVectorXd(n), Eigen::RowVectorXd(n)};
  auto wrap = [&](double x) {
    if (!angular) return x;
    return std::remainder(x, 2.0 * std::numbers::pi);
  };
  for (int which = 0; which < 3; ++which) {
    for (Eigen::Index k = 0; k < n; ++k) {
      State plus = s, minus = s;
      Eigen::VectorXd& vp = which == 0 ? plus.q : which == 1 ? plus.qp : plus.qpp;
      Eigen::VectorXd& vm = which == 0 ? minus.q : which == 1 ? minus.qp : minus.qpp;
      const double h = step * std::max(1.0, std::abs(vp[k]));
      vp[k] += h;
      vm[k] -= h;
      const double derivative = wrap(measure(sensor, plus) - measure(sensor, minus)) / (2.0 * h);
      (which == 0 ? fd.hq : which == 1 ? fd.hqp : fd.hqpp)[k] = derivative;
    }
  }
  return fd;
}

std::vector<std::shared_ptr<const mbobs::Model>> models() {
  std::vector<std::shared_ptr<const mbobs::Model>> out;
  out.push_back(std::make_shared<mbobs::models::FourBar>());
#ifdef MBOBS_TEST_HAVE_FIVEBAR
  out.push_back(std::make_shared<mbobs::models::FiveBar>());
#endif
  return out;
}

}  // namespace sensor_test

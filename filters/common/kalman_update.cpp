#include "kalman_update.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "mbobs/error.hpp"
#include "small_cholesky.hpp"

namespace mbobs::filters {
namespace {
// Up to this size the test of isPositiveDefinite runs as plain loops: the states of the
// linkages and the vehicle (2 to 28), where LLT's blocked kernels cost more in dispatch than
// in arithmetic.
constexpr Eigen::Index kPlainCholeskyLimit = 32;
// Batch updates of up to this many readings on such states run as plain loops too (the
// five-bar's two gyroscopes; the vehicle configs update sequentially).
constexpr int kPlainBatchReadings = 8;

}  // namespace

KalmanUpdate::KalmanUpdate(int stateSize, int channels)
    : H_(channels, stateSize), S_(channels, channels), HP_(channels, stateSize),
      Kt_(channels, stateSize), nu_(channels), rn_(channels), whitened_(channels),
      ph_(stateSize), nis_(std::numeric_limits<double>::quiet_NaN()) {}

void KalmanUpdate::setGates(const Eigen::VectorXd& gateChi2) {
  if (gateChi2.size() != 0 && gateChi2.size() != nu_.size())
    throw InputError("measurement gates: " + std::to_string(gateChi2.size()) + " entries for " +
                     std::to_string(nu_.size()) + " channels");
  for (Eigen::Index c = 0; c < gateChi2.size(); ++c)
    if (!(gateChi2[c] >= 0.0) || !std::isfinite(gateChi2[c]))
      throw InputError("measurement gate of channel " + std::to_string(c) +
                       ": expected a finite number >= 0 (0: no gate), got " + std::to_string(gateChi2[c]));
  gates_ = gateChi2;
}

bool KalmanUpdate::gated(const Eigen::MatrixXd& P, const Eigen::MatrixXd& H, Eigen::Index channel,
                         double innovation, double variance) {
  if (gates_.size() == 0 || gates_[channel] <= 0.0) return false;
  ph_.noalias() = P * H.row(channel).transpose();
  const double s = H.row(channel).dot(ph_) + variance;
  return !(innovation * innovation <= gates_[channel] * s);
}

void KalmanUpdate::clear() {
  applied_ = 0;
  nis_ = std::numeric_limits<double>::quiet_NaN();
}

int KalmanUpdate::apply(Eigen::MatrixXd& P, const Eigen::MatrixXd& H,
                        const Eigen::VectorXd& innovation, const Eigen::VectorXd& variance,
                        const Eigen::Array<bool, Eigen::Dynamic, 1>& available,
                        Eigen::VectorXd& dx, FilterHealth& health) {
  if (sequential_) return applySequential(P, H, innovation, variance, available, dx, health);
  dx.setZero();
  int k = 0;
  Eigen::Index first = -1;  // the first channel used; its row is copied once a second one comes
  for (Eigen::Index c = 0; c < innovation.size(); ++c) {
    if (!available[c]) continue;
    if (!std::isfinite(innovation[c])) {
      ++health.skippedNonFinite;
      continue;
    }
    if (gated(P, H, c, innovation[c], variance[c])) {
      ++health.gated;
      continue;
    }
    if (k == 0) first = c;
    if (k == 1) H_.row(0) = H.row(first);
    if (k >= 1) H_.row(k) = H.row(c);
    nu_[k] = innovation[c];
    rn_[k] = variance[c];
    ++k;
  }
  clear();
  if (k == 0) return 0;
  if (k == 1) {
    // One reading: S is a scalar and the batch formulas are the sequential one (the general
    // path's Cholesky and products of a 1-row matrix cost several times the arithmetic).
    double s = 0.0;
    if (scalarUpdate(P, H, first, nu_[0], rn_[0], 0.0, dx, s) != ScalarOutcome::applied) {
      ++health.notPositiveDefinite;
      return 0;
    }
    return accept(P, 1, nu_[0] * nu_[0] / s, health);
  }
  if (k <= kPlainBatchReadings && P.rows() <= kPlainCholeskyLimit) return plainBatch(P, k, dx, health);  // k ≥ 2 here
  auto Hk = H_.topRows(k);
  auto HP = HP_.topRows(k);
  HP.noalias() = Hk * P;
  Eigen::Ref<Eigen::MatrixXd> S = S_.topLeftCorner(k, k);
  S.noalias() = HP * Hk.transpose();
  S.diagonal() += rn_.head(k);
  // LLT's pivot test (x ≤ 0) lets a NaN through: a non-finite S is refused as not positive.
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(S);
  if (llt.info() != Eigen::Success || !llt.matrixLLT().allFinite()) {
    ++health.notPositiveDefinite;
    return 0;
  }
  // νᵀ S⁻¹ ν = |L⁻¹ ν|² with S = L Lᵀ.
  auto whitened = whitened_.head(k);
  whitened = nu_.head(k);
  llt.matrixL().solveInPlace(whitened);
  const double nis = whitened.squaredNorm();
  // Kᵀ = S⁻¹ H P (S and P symmetric); δx = K ν; P ← P − K H P.
  Eigen::Ref<Eigen::MatrixXd> Kt = Kt_.topRows(k);
  Kt = HP;
  llt.solveInPlace(Kt);
  dx.noalias() = Kt.transpose() * nu_.head(k);
  P.noalias() -= Kt.transpose() * HP;
  return accept(P, k, nis, health);
}

namespace {
// The batch formulas on K readings (compile-time, so that the loops over readings unroll: with
// a run-time count of 2 they spend more in vector prologues than in arithmetic), column-major
// storage with leading dimension ld: h (K×n rows of H), p (n×n), and the outputs hp = H P,
// kt = S⁻¹ H P (K×n each). Returns false, before touching P and δx, if S is not positive
// definite.
template <int K>
bool plainBatchKernel(Eigen::Index n, Eigen::Index ld, const double* h, const double* rn, const double* nu,
                      double* p, double* hp, double* kt, double* dx, double& nis) {
  // HP = H P.
  for (Eigen::Index j = 0; j < n; ++j) {
    double target[K] = {};
    const double* column = p + j * n;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double pij = column[i];
      const double* hColumn = h + i * ld;
      for (int a = 0; a < K; ++a) target[a] += hColumn[a] * pij;
    }
    for (int a = 0; a < K; ++a) hp[j * ld + a] = target[a];
  }
  // S = HP Hᵀ + Rn (its lower triangle, column-major K×K), then L Lᵀ = S in place.
  double L[K * K] = {};
  for (Eigen::Index j = 0; j < n; ++j) {
    const double* hpColumn = hp + j * ld;
    const double* hColumn = h + j * ld;
    for (int b = 0; b < K; ++b)
      for (int a = b; a < K; ++a) L[b * K + a] += hpColumn[a] * hColumn[b];
  }
  for (int a = 0; a < K; ++a) L[a * K + a] += rn[a];
  if (!choleskyAccepts<K>(L, L, K, K)) return false;
  // νᵀ S⁻¹ ν = |L⁻¹ ν|².
  nis = 0.0;
  {
    double w[K];
    for (int a = 0; a < K; ++a) {
      double value = nu[a];
      for (int c = 0; c < a; ++c) value -= L[c * K + a] * w[c];
      w[a] = value / L[a * K + a];
      nis += w[a] * w[a];
    }
  }
  // Kᵀ = S⁻¹ HP column by column (L, then Lᵀ), δx = K ν.
  for (Eigen::Index j = 0; j < n; ++j) {
    double x[K];
    for (int a = 0; a < K; ++a) {
      double value = hp[j * ld + a];
      for (int c = 0; c < a; ++c) value -= L[c * K + a] * x[c];
      x[a] = value / L[a * K + a];
    }
    for (int a = K - 1; a >= 0; --a) {
      double value = x[a];
      for (int c = a + 1; c < K; ++c) value -= L[a * K + c] * x[c];
      x[a] = value / L[a * K + a];
    }
    double correction = 0.0;
    for (int a = 0; a < K; ++a) {
      kt[j * ld + a] = x[a];
      correction += x[a] * nu[a];
    }
    dx[j] = correction;
  }
  // P ← P − K HP.
  for (Eigen::Index j = 0; j < n; ++j) {
    double* column = p + j * n;
    const double* hpColumn = hp + j * ld;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double* ktColumn = kt + i * ld;
      double sum = 0.0;
      for (int a = 0; a < K; ++a) sum += ktColumn[a] * hpColumn[a];
      column[i] -= sum;
    }
  }
  return true;
}
}  // namespace

int KalmanUpdate::plainBatch(Eigen::MatrixXd& P, int k, Eigen::VectorXd& dx, FilterHealth& health) {
  const Eigen::Index n = P.rows(), ld = H_.rows();
  double nis = 0.0;
  bool positive = false;
  auto run = [&]<int K>() {
    positive = plainBatchKernel<K>(n, ld, H_.data(), rn_.data(), nu_.data(), P.data(), HP_.data(), Kt_.data(),
                                   dx.data(), nis);
  };
  switch (k) {
    case 2: run.template operator()<2>(); break;
    case 3: run.template operator()<3>(); break;
    case 4: run.template operator()<4>(); break;
    case 5: run.template operator()<5>(); break;
    case 6: run.template operator()<6>(); break;
    case 7: run.template operator()<7>(); break;
    case 8: run.template operator()<8>(); break;
    default: throw Error("KalmanUpdate: plainBatch called with " + std::to_string(k) + " readings");
  }
  if (!positive) {
    ++health.notPositiveDefinite;
    return 0;
  }
  return accept(P, k, nis, health);
}

int KalmanUpdate::applySequential(Eigen::MatrixXd& P, const Eigen::MatrixXd& H,
                                  const Eigen::VectorXd& innovation, const Eigen::VectorXd& variance,
                                  const Eigen::Array<bool, Eigen::Dynamic, 1>& available,
                                  Eigen::VectorXd& dx, FilterHealth& health) {
  dx.setZero();
  clear();
  int k = 0;
  double nis = 0.0;
  for (Eigen::Index c = 0; c < innovation.size(); ++c) {
    if (!available[c]) continue;
    if (!std::isfinite(innovation[c])) {
      ++health.skippedNonFinite;
      continue;
    }
    // The innovation left after the readings already applied (H linearised once, at the
    // predicted state, for all of them).
    const double residual = innovation[c] - H.row(c).dot(dx);
    const double gate = gates_.size() != 0 && gates_[c] > 0.0 ? gates_[c] : 0.0;
    double s = 0.0;
    const auto outcome = scalarUpdate(P, H, c, residual, variance[c], gate, dx, s);
    if (outcome == ScalarOutcome::notPositive) {
      ++health.notPositiveDefinite;
      continue;
    }
    if (outcome == ScalarOutcome::gated) {
      ++health.gated;
      continue;
    }
    nis += residual * residual / s;
    nu_[k] = innovation[c];
    ++k;
  }
  if (k == 0) return 0;
  return accept(P, k, nis, health);
}

int KalmanUpdate::accept(Eigen::MatrixXd& P, int applied, double nis, FilterHealth& health) {
  symmetrize(P);
  applied_ = applied;
  nis_ = nis;
  ++health.updates;
  return applied;
}

KalmanUpdate::ScalarOutcome KalmanUpdate::scalarUpdate(Eigen::MatrixXd& P, const Eigen::MatrixXd& H,
                                                       Eigen::Index channel, double residual, double variance,
                                                       double gate, Eigen::VectorXd& dx, double& s) {
  // Coefficient-based products: the states are few (2 on a four-bar, 14 on the vehicle), where
  // Eigen's blocked matrix–vector kernels cost more in dispatch than in arithmetic.
  // (Column by column, so that the inner loops run over contiguous entries of P.)
  const Eigen::Index n = P.rows(), hStride = H.rows();
  const double* h = H.data() + channel;  // row `channel`: entry j at h[j * hStride]
  double* p = P.data();
  double* ph = ph_.data();
  for (Eigen::Index i = 0; i < n; ++i) ph[i] = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double hj = h[j * hStride];
    if (hj == 0.0) continue;  // a reading sees few of the states
    const double* column = p + j * n;
    for (Eigen::Index i = 0; i < n; ++i) ph[i] += column[i] * hj;
  }
  s = variance;
  for (Eigen::Index i = 0; i < n; ++i) s += h[i * hStride] * ph[i];
  if (!(s > 0.0) || !std::isfinite(s)) return ScalarOutcome::notPositive;
  if (gate > 0.0 && !(residual * residual <= gate * s)) return ScalarOutcome::gated;
  // k = P hᵀ / s;  δx += k r;  P ← P − k (P hᵀ)ᵀ.
  const double gain = residual / s;
  const double inverse = 1.0 / s;
  for (Eigen::Index j = 0; j < n; ++j) {
    dx[j] += gain * ph[j];
    const double scaled = inverse * ph[j];
    double* column = p + j * n;
    for (Eigen::Index i = 0; i < n; ++i) column[i] -= ph[i] * scaled;
  }
  return ScalarOutcome::applied;
}

int finiteReadings(const Measurement& measurement, int* channels, FilterHealth& health) {
  int k = 0;
  for (Eigen::Index c = 0; c < measurement.values.size(); ++c) {
    if (!measurement.available[c]) continue;
    if (!std::isfinite(measurement.values[c])) {
      ++health.skippedNonFinite;
      continue;
    }
    channels[k++] = static_cast<int>(c);
  }
  return k;
}

void symmetrize(Eigen::MatrixXd& P) {
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    for (Eigen::Index j = i + 1; j < P.cols(); ++j) P(i, j) = P(j, i) = 0.5 * (P(i, j) + P(j, i));
}

bool isPositiveDefinite(const Eigen::MatrixXd& P, Eigen::MatrixXd& scratch) {
  const Eigen::Index n = P.rows();
  if (scratch.rows() != n || scratch.cols() != n) scratch.resize(n, n);
  if (n > kPlainCholeskyLimit) {
    scratch = P;
    return blockedCholeskyInPlace(scratch);
  }
  switch (n) {
    case 2: return choleskyAccepts<2>(P.data(), scratch.data(), n, n);
    case 4: return choleskyAccepts<4>(P.data(), scratch.data(), n, n);
    default: return choleskyAccepts<0>(P.data(), scratch.data(), n, n);
  }
}

}  // namespace mbobs::filters

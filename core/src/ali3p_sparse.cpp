// ALI3-P on the sparse path: the same iteration as ali3p.cpp (spec §3.5), with Φq, M, K, C on
// the model's sparsity patterns and the tangent matrix
//   T = M + Δt/2·C + Δt²/4·(K + α Φqᵀ Φq)
// assembled on a fixed pattern and factorized by sparse Cholesky (CHOLMOD). T is symmetric
// positive definite when M and C are symmetric positive semi-definite, K is symmetric and small
// against the other terms, and no direction is both massless and unconstrained (the angle
// coordinates are tied by their constraints); the sparse path uses the symmetric parts of K and
// C (SparseEvaluation::forceJacobians forms them) and takes M's symmetry on trust (it reads one
// triangle of each).
//
// Symbolic work once per stepper (patterns, the fill-reducing ordering and the factor's
// structure, the map from each term to its slot of T); per Newton iteration only the numeric
// refactorization.
#include <set>

#include "mbobs/dynamics.hpp"
#include "mbobs/linear_solver.hpp"
#include "sparse_evaluation.hpp"

namespace mbobs {
namespace {

class Ali3pSparse final : public TimeStepper {
public:
  Ali3pSparse(const Model& model, Ali3pOptions options)
      : model_(model), options_(options), evaluation_(model) {
    const int n = model.coordinateCount();
    const int m = model.constraintCount();
    const auto& J = evaluation_.jacobianPattern();
    const auto& Mp = evaluation_.massPattern();
    const auto& F = evaluation_.forcePattern();
    jacobian_.resize(static_cast<Eigen::Index>(J.size()));
    mass_.resize(static_cast<Eigen::Index>(Mp.size()));
    stiffness_.resize(static_cast<Eigen::Index>(F.size()));
    damping_.resize(static_cast<Eigen::Index>(F.size()));
    if (model.hasConstantMassMatrix()) evaluation_.massMatrix(Eigen::VectorXd::Zero(n), mass_);

    // The pattern of T: M, K/C and, row by row of Φq, every pair of its entries.
    std::vector<std::pair<int, int>> entries;
    for (std::size_t k = 0; k < Mp.size(); ++k) entries.emplace_back(Mp.row[k], Mp.col[k]);
    for (std::size_t k = 0; k < F.size(); ++k) entries.emplace_back(F.row[k], F.col[k]);
    rowEntries_.assign(static_cast<std::size_t>(m), {});
    for (std::size_t k = 0; k < J.size(); ++k) rowEntries_[static_cast<std::size_t>(J.row[k])].push_back(static_cast<int>(k));
    for (const auto& row : rowEntries_)
      for (std::size_t a = 0; a < row.size(); ++a)
        for (std::size_t b = a; b < row.size(); ++b)
          entries.emplace_back(J.col[static_cast<std::size_t>(row[a])], J.col[static_cast<std::size_t>(row[b])]);
    tangent_ = makeCholmodSolver(n, entries);

    // Where each term goes. A symmetric matrix listed in both triangles contributes each pair
    // once (from its upper entry); one listed in a single triangle contributes what it lists.
    auto slotsOf = [&](const SparsityPattern& p) {
      std::set<std::pair<int, int>> present;
      for (std::size_t k = 0; k < p.size(); ++k) present.emplace(p.row[k], p.col[k]);
      std::vector<int> slots(p.size(), -1);
      for (std::size_t k = 0; k < p.size(); ++k) {
        const int r = p.row[k], c = p.col[k];
        if (r <= c || present.count({c, r}) == 0) slots[k] = tangent_->slot(r, c);
      }
      return slots;
    };
    massSlots_ = slotsOf(Mp);
    forceSlots_ = slotsOf(F);
    for (const auto& row : rowEntries_)
      for (std::size_t a = 0; a < row.size(); ++a)
        for (std::size_t b = a; b < row.size(); ++b) {
          pairSlot_.push_back(tangent_->slot(J.col[static_cast<std::size_t>(row[a])],
                                             J.col[static_cast<std::size_t>(row[b])]));
          pairFirst_.push_back(row[a]);
          pairSecond_.push_back(row[b]);
        }

    // One numeric factorization and one solve now (with the identity on T's pattern), so that
    // CHOLMOD allocates the factor's values and its solve workspaces here, not in the first step.
    std::fill_n(tangent_->values(), tangent_->entryCount(), 0.0);
    for (int i = 0; i < n; ++i) tangent_->values()[tangent_->slot(i, i)] = 1.0;
    tangent_->factorize();
    Eigen::VectorXd warm = Eigen::VectorXd::Zero(n);
    tangent_->solve(warm, warm);

    phi_.resize(m);
    lambda_ = Eigen::VectorXd::Zero(m);
    previousAcceleration_ = Eigen::VectorXd::Zero(n);
    Q_.resize(n);
    extra_ = Eigen::VectorXd::Zero(n);
    residual_.resize(n);
    delta_.resize(n);
    qpHat_.resize(n);
    qppHat_.resize(n);
    work_.resize(n);
    velocityTerm_.resize(m);
    multiplierForce_.resize(m);
    constraintResidual_.resize(m);
    b_ = Eigen::VectorXd::Zero(m);
    bDot_ = Eigen::VectorXd::Zero(m);
    bDdot_ = Eigen::VectorXd::Zero(m);
  }

  std::string name() const override { return "ali3p-sparse"; }
  const Model& model() const override { return model_; }
  Eigen::VectorXd& extraForce() override { return extra_; }
  void reset() override {
    lambda_.setZero();
    previousAcceleration_.setZero();
    started_ = false;
  }
  void accelerations(ConstVectorRef q, ConstVectorRef qp, double t, VectorRef qpp) override {
    if (!matrixR_) matrixR_ = makeMatrixR(model_);
    matrixR_->extraForce() = extra_;
    matrixR_->accelerations(q, qp, t, qpp);
  }

  StepReport step(State& s, double dt) override {
    const double alpha = options_.penalty;
    const double h2 = 0.25 * dt * dt;
    const double tNew = s.t + dt;
    const bool driven = model_.hasDrivingConstraints();
    if (driven) model_.drivingTerms(tNew, b_, bDot_, bDdot_);  // Φ(q) = b(t) at t_{n+1}
    if (!started_ && options_.startFromGivenAcceleration) previousAcceleration_ = s.qpp;
    started_ = true;
    const auto& a = previousAcceleration_;
    qpHat_ = -((2.0 / dt) * s.q + s.qp);
    qppHat_ = -((4.0 / (dt * dt)) * s.q + (4.0 / dt) * s.qp + a);
    s.q += dt * s.qp + (0.5 * dt * dt) * a;
    s.qp = (2.0 / dt) * s.q + qpHat_;
    s.qpp = (4.0 / (dt * dt)) * s.q + qppHat_;

    const auto& J = evaluation_.jacobianPattern();
    const auto& Mp = evaluation_.massPattern();
    const auto& F = evaluation_.forcePattern();
    StepReport report;
    report.converged = false;
    while (report.iterations < options_.maxIterations) {
      if (!model_.hasConstantMassMatrix()) evaluation_.massMatrix(s.q, mass_);
      evaluation_.jacobian(s.q, jacobian_);
      model_.constraints(s.q, phi_);
      if (driven) phi_ -= b_;
      model_.forces(s.q, s.qp, tNew, Q_);
      Q_ += extra_;
      evaluation_.forceJacobians(s.q, s.qp, tNew, stiffness_, damping_);
      multiplierForce_ = alpha * phi_ + lambda_;
      residual_ = -Q_;
      detail::multiplyAdd(Mp, mass_, s.qpp, 1.0, residual_);
      detail::multiplyTransposeAdd(J, jacobian_, multiplierForce_, 1.0, residual_);
      residual_ *= h2;
      assembleTangent(dt);
      tangent_->factorize();
      tangent_->solve(residual_, delta_);
      s.q -= delta_;
      s.qp = (2.0 / dt) * s.q + qpHat_;
      s.qpp = (4.0 / (dt * dt)) * s.q + qppHat_;
      model_.constraints(s.q, phi_);
      if (driven) phi_ -= b_;
      lambda_ += alpha * phi_;
      ++report.iterations;
      report.correctionNorm = delta_.norm();
      if (report.correctionNorm <= options_.tolerance) {
        report.converged = true;
        break;
      }
    }
    // Mass-orthogonal projections with the last tangent matrix and Jacobian (see ali3p.cpp),
    // W = M + Δt/2·C + Δt²/4·K applied entry by entry.
    auto applyW = [&](const Eigen::VectorXd& x) {
      work_.setZero();
      detail::multiplyAdd(Mp, mass_, x, 1.0, work_);
      detail::multiplyAdd(F, damping_, x, 0.5 * dt, work_);
      detail::multiplyAdd(F, stiffness_, x, h2, work_);
    };
    for (int pass = 0; pass < options_.maxProjections; ++pass) {
      applyW(s.qp);
      if (driven) detail::multiplyTransposeAdd(J, jacobian_, bDot_, h2 * alpha, work_);  // Φt = −ḃ
      tangent_->solve(work_, s.qp);
      constraintResidual_.setZero();
      detail::multiplyAdd(J, jacobian_, s.qp, 1.0, constraintResidual_);
      if (driven) constraintResidual_ -= bDot_;
      if (constraintResidual_.lpNorm<Eigen::Infinity>() <= options_.projectionTolerance) break;
    }
    model_.constraintJacobianDotTimesVelocity(s.q, s.qp, velocityTerm_);
    if (driven) velocityTerm_ -= bDdot_;  // Φ̇q q̇ + Φtt with Φtt = −b̈
    for (int pass = 0; pass < options_.maxProjections; ++pass) {
      applyW(s.qpp);
      detail::multiplyTransposeAdd(J, jacobian_, velocityTerm_, -h2 * alpha, work_);
      tangent_->solve(work_, s.qpp);
      constraintResidual_ = velocityTerm_;
      detail::multiplyAdd(J, jacobian_, s.qpp, 1.0, constraintResidual_);
      if (constraintResidual_.lpNorm<Eigen::Infinity>() <= options_.projectionTolerance) break;
    }
    previousAcceleration_ = s.qpp;
    s.t = tNew;
    return report;
  }

private:
  void assembleTangent(double dt) {
    const double h2 = 0.25 * dt * dt;
    const double penalty = h2 * options_.penalty;
    double* T = tangent_->values();
    std::fill_n(T, tangent_->entryCount(), 0.0);
    for (std::size_t k = 0; k < massSlots_.size(); ++k)
      if (massSlots_[k] >= 0) T[massSlots_[k]] += mass_[static_cast<Eigen::Index>(k)];
    for (std::size_t k = 0; k < forceSlots_.size(); ++k)
      if (forceSlots_[k] >= 0)
        T[forceSlots_[k]] += 0.5 * dt * damping_[static_cast<Eigen::Index>(k)] +
                             h2 * stiffness_[static_cast<Eigen::Index>(k)];
    for (std::size_t k = 0; k < pairSlot_.size(); ++k)
      T[pairSlot_[k]] += penalty * jacobian_[pairFirst_[k]] * jacobian_[pairSecond_[k]];
  }

  const Model& model_;
  Ali3pOptions options_;
  detail::SparseEvaluation evaluation_;
  std::unique_ptr<SparseSpdSolver> tangent_;
  std::vector<std::vector<int>> rowEntries_;  ///< pattern entries of Φq, by row
  std::vector<int> massSlots_, forceSlots_, pairSlot_, pairFirst_, pairSecond_;
  Eigen::VectorXd jacobian_, mass_, stiffness_, damping_;
  Eigen::VectorXd phi_, lambda_, previousAcceleration_, Q_, extra_, residual_, delta_, qpHat_,
      qppHat_, work_, velocityTerm_, multiplierForce_, constraintResidual_, b_, bDot_, bDdot_;
  std::unique_ptr<AccelerationSolver> matrixR_;
  bool started_ = false;
};

}  // namespace

std::unique_ptr<TimeStepper> makeAli3pSparse(const Model& model, Ali3pOptions options) {
  return std::make_unique<Ali3pSparse>(model, options);
}

}  // namespace mbobs

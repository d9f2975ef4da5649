#include "mbobs/index_ops.hpp"
#include "mbobs/kinematics.hpp"

#include <algorithm>
#include <cmath>

#include "least_squares.hpp"
#include "lu_factorization.hpp"
#include "sparse_evaluation.hpp"
#include "sparse_lu.hpp"

namespace mbobs {
namespace {
// ‖Φ(q) − b‖₂, leaving Φ(q) − b in phi (for Kinematics::newtonStep). A free function so that it
// inlines: the exported members of Kinematics are called through the PLT.
inline double residualNorm(const Model& model, ConstVectorRef q, const Eigen::VectorXd& b, Eigen::VectorXd& phi) {
  model.constraints(q, phi);
  phi -= b;
  return phi.norm();
}
}  // namespace

struct Kinematics::Factorization {
  explicit Factorization(Eigen::Index m) : lu(m) {}
  detail::LuFactorization lu;  // the dense path
  // The dense path of a model with redundant constraints (null otherwise): Φd is m×(n−f) of
  // full column rank, its solves least squares, exact on the consistent right-hand sides.
  std::unique_ptr<detail::LeastSquaresFactorization> redundant;

  // The sparse path (all null / empty on the dense path): Φq on the model's pattern, and for
  // each of its entries the slot of Φd it fills or the column of Φi it belongs to.
  std::unique_ptr<detail::SparseEvaluation> evaluation;
  std::unique_ptr<detail::SparseLu> dependent;
  Eigen::VectorXd jacobian;
  std::vector<int> dependentSlot, independentColumn;
  mutable bool denseJacobianStale = true;
};

Kinematics::Kinematics(const Model& model, PositionSolverOptions options)
    : model_(model), options_(options) {
  const int n = model.coordinateCount();
  const int m = model.constraintCount();
  const int f = model.dofCount();
  if (m < n - f)
    throw InputError("model '" + model.name() + "': " + std::to_string(m) +
                     " constraints for " + std::to_string(n) + " coordinates and " +
                     std::to_string(f) + " DOFs; expected m ≥ n − f (m − (n − f) of them redundant)");
  const bool redundant = m > n - f;
  if (redundant && options_.linearSolver == LinearSolverChoice::sparse)
    throw InputError("model '" + model.name() + "': " + std::to_string(m - (n - f)) +
                     " redundant constraint(s): the kinematics solve them on the dense path only, "
                     "expected linear_solver \"dense\" or \"auto\", got \"sparse\"");
  q_ = Eigen::VectorXd::Zero(n);
  phi_.resize(m);
  phiq_.resize(m, n);
  phiIndependent_.resize(m, f);
  columns_.resize(m, std::max(f, 1));
  R_ = Eigen::MatrixXd::Zero(n, f);
  rhs_.resize(m);
  delta_.resize(m);
  velocityTerm_.resize(m);
  b_ = Eigen::VectorXd::Zero(m);
  bDot_ = Eigen::VectorXd::Zero(m);
  bDdot_ = Eigen::VectorXd::Zero(m);
  if (!redundant && mbobs::usesSparsePath(model, options_.linearSolver)) {
    lu_ = std::make_unique<Factorization>(0);
    auto& sp = *lu_;
    sp.evaluation = std::make_unique<detail::SparseEvaluation>(model);
    const auto& pattern = sp.evaluation->jacobianPattern();
    sp.jacobian = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(pattern.size()));
    std::vector<int> position(static_cast<std::size_t>(n), -1);  // column of q → column of Φd or Φi
    std::vector<bool> independent(static_cast<std::size_t>(n), false);
    const auto& dep = model.dependentIndices();
    const auto& ind = model.independentIndices();
    for (std::size_t k = 0; k < dep.size(); ++k) position[static_cast<std::size_t>(dep[k])] = static_cast<int>(k);
    for (std::size_t k = 0; k < ind.size(); ++k) {
      position[static_cast<std::size_t>(ind[k])] = static_cast<int>(k);
      independent[static_cast<std::size_t>(ind[k])] = true;
    }
    std::vector<std::pair<int, int>> entries;
    for (std::size_t k = 0; k < pattern.size(); ++k)
      if (!independent[static_cast<std::size_t>(pattern.col[k])])
        entries.emplace_back(pattern.row[k], position[static_cast<std::size_t>(pattern.col[k])]);
    sp.dependent = std::make_unique<detail::SparseLu>(m, entries);
    sp.dependentSlot.assign(pattern.size(), -1);
    sp.independentColumn.assign(pattern.size(), -1);
    for (std::size_t k = 0; k < pattern.size(); ++k) {
      const auto col = static_cast<std::size_t>(pattern.col[k]);
      if (independent[col])
        sp.independentColumn[k] = position[col];
      else
        sp.dependentSlot[k] = sp.dependent->slot(pattern.row[k], position[col]);
    }
    // A first factorization now, at the initial guess, so that KLU allocates its factors here
    // and not in the first step (a singular guess just leaves that to the first step).
    try {
      evaluateJacobian(model.initialPositionGuess());
      factorize();
    } catch (const NumericalError&) {
    }
  } else if (redundant) {
    lu_ = std::make_unique<Factorization>(0);
    lu_->redundant = std::make_unique<detail::LeastSquaresFactorization>(m, n - f);
  } else {
    lu_ = std::make_unique<Factorization>(m);
  }
}

bool Kinematics::usesSparsePath() const { return lu_->dependent != nullptr; }

long Kinematics::fullFactorizations() const {
  return lu_->dependent ? lu_->dependent->fullFactorizations() : 0;
}

const Eigen::MatrixXd& Kinematics::constraintJacobian() const {
  if (lu_->dependent && lu_->denseJacobianStale) {
    const auto& pattern = lu_->evaluation->jacobianPattern();
    phiq_.setZero();
    for (std::size_t k = 0; k < pattern.size(); ++k)
      phiq_(pattern.row[k], pattern.col[k]) = lu_->jacobian[static_cast<Eigen::Index>(k)];
    lu_->denseJacobianStale = false;
  }
  return phiq_;
}

void Kinematics::evaluateJacobian(ConstVectorRef q) {
  if (lu_->dependent) {
    lu_->evaluation->jacobian(q, lu_->jacobian);
    lu_->denseJacobianStale = true;
  } else {
    model_.constraintJacobian(q, phiq_);
  }
}

void Kinematics::solveDependentColumns(double* block, Eigen::Index count) {
  const Eigen::Index m = phiIndependent_.rows();
  if (lu_->dependent) {
    for (Eigen::Index j = 0; j < count; ++j) lu_->dependent->solve(block + j * m);
    return;
  }
  if (lu_->redundant) {  // the n − f unknowns of each column in its first entries
    for (Eigen::Index j = 0; j < count; ++j) lu_->redundant->solve(block + j * m, block + j * m);
    return;
  }
  lu_->lu.solveColumnsInPlace(block, m, count);
}

void Kinematics::solveDependent(ConstVectorRef rhs, Eigen::VectorXd& out) {
  if (lu_->dependent) {
    out = rhs;
    lu_->dependent->solve(out.data());
  } else if (lu_->redundant) {
    lu_->redundant->solve(rhs.data(), out.data());
  } else {
    lu_->lu.solve(rhs, out);
  }
}

Kinematics::~Kinematics() = default;

void Kinematics::setTime(double t) {
  time_ = t;
  if (model_.hasDrivingConstraints()) model_.drivingTerms(t, b_, bDot_, bDdot_);
}

void Kinematics::factorize() {
  if (lu_->dependent) {
    auto& sp = *lu_;
    double* values = sp.dependent->values();
    phiIndependent_.setZero();
    bool finite = true;
    for (Eigen::Index k = 0; k < sp.jacobian.size(); ++k) {
      const double v = sp.jacobian[k];
      finite = finite && std::isfinite(v);
      const auto e = static_cast<std::size_t>(k);
      if (sp.dependentSlot[e] >= 0)
        values[sp.dependentSlot[e]] = v;
      else
        phiIndependent_(sp.evaluation->jacobianPattern().row[e], sp.independentColumn[e]) = v;
    }
    if (finite) {
      try {
        sp.dependent->factorize();
        return;
      } catch (const NumericalError&) {
      }
    }
    throw NumericalError("model '" + model_.name() +
                         "': the dependent block of the constraint Jacobian is singular "
                         "(a singular configuration or a NaN state)");
  }
  const auto& dep = model_.dependentIndices();
  const auto& ind = model_.independentIndices();
  gatherColumns(phiq_, ind, phiIndependent_);
  const bool factorized = lu_->redundant ? lu_->redundant->factorizeColumns(phiq_.data(), phiq_.rows(), dep, 1e-12)
                                         : lu_->lu.factorizeColumns(phiq_.data(), phiq_.rows(), dep, 1e-14);
  if (!factorized)
    throw NumericalError("model '" + model_.name() +
                         "': the dependent block of the constraint Jacobian is singular "
                         "(a singular configuration or a NaN state)");
}

void Kinematics::setConfiguration(ConstVectorRef q) {
  q_ = q;
  evaluateJacobian(q_);
  factorize();
  computeR();
}

void Kinematics::setConfiguration(ConstVectorRef q, const Eigen::MatrixXd& constraintJacobian) {
  if (lu_->dependent) {
    setConfiguration(q);
    return;
  }
  if (constraintJacobian.rows() != phiq_.rows() || constraintJacobian.cols() != phiq_.cols())
    throw Error("model '" + model_.name() + "': a constraint Jacobian of " + std::to_string(constraintJacobian.rows()) +
                "x" + std::to_string(constraintJacobian.cols()) + " given, expected " +
                std::to_string(phiq_.rows()) + "x" + std::to_string(phiq_.cols()));
  q_ = q;
  const double* source = constraintJacobian.data();
  double* target = phiq_.data();
  for (Eigen::Index k = 0; k < phiq_.size(); ++k) target[k] = source[k];
  factorize();
  computeR();
}

void Kinematics::computeR() {
  const auto& dep = model_.dependentIndices();
  const auto& ind = model_.independentIndices();
  const Eigen::Index m = phiIndependent_.rows(), n = R_.rows();
  const int f = model_.dofCount();
  // −Φd⁻¹ Φi, all f columns in one solve call; entry by entry around it, as R's columns are
  // short on the linkages (5 to 16), where column assignments cost more in dispatch than in
  // copying.
  double* block = columns_.data();
  const double* independent = phiIndependent_.data();
  for (Eigen::Index k = 0; k < m * f; ++k) block[k] = -independent[k];
  solveDependentColumns(block, f);
  for (int i = 0; i < f; ++i) {
    double* column = R_.data() + i * n;
    const double* solved = block + i * m;
    scatter(solved, dep, column);
    fill(ind, 0.0, column);
    column[ind[static_cast<std::size_t>(i)]] = 1.0;
  }
}

void Kinematics::factorizeAt(ConstVectorRef q) {
  q_ = q;
  evaluateJacobian(q_);
  factorize();
}

void Kinematics::newtonStep(VectorRef q) {
  rhs_ = -phi_;
  solveDependent(rhs_, delta_);
  scatterAdd(delta_, model_.dependentIndices(), q);
}

PositionSolveReport Kinematics::newtonPosition(VectorRef q, double tolerance, int maxIterations,
                                               bool refactorize) {
  PositionSolveReport report;
  report.residualNorm = residualNorm(model_, q, b_, phi_);
  while (!(report.residualNorm <= tolerance) && report.iterations < maxIterations) {
    if (refactorize) {
      evaluateJacobian(q);
      factorize();
    }
    newtonStep(q);
    report.residualNorm = residualNorm(model_, q, b_, phi_);
    ++report.iterations;
  }
  report.converged = report.residualNorm <= tolerance;
  return report;
}

PositionSolveReport Kinematics::solvePosition(VectorRef q, bool computeNullSpace) {
  const auto report = newtonPosition(q, options_.tolerance, options_.maxIterations, true);
  if (computeNullSpace)
    setConfiguration(q);
  else
    factorizeAt(q);
  return report;
}

PositionSolveReport Kinematics::projectPosition(VectorRef q, double tolerance, int maxIterations) {
  return newtonPosition(q, tolerance, maxIterations, false);
}

double Kinematics::projectPositionOnce(VectorRef q, double tolerance) {
  const double before = residualNorm(model_, q, b_, phi_);
  if (!(before <= tolerance)) newtonStep(q);
  return before;
}

void Kinematics::solveVelocity(ConstVectorRef zp, VectorRef qp) {
  rhs_.noalias() = -phiIndependent_.lazyProduct(zp);
  rhs_ += bDot_;
  solveDependent(rhs_, delta_);
  scatter(delta_, model_.dependentIndices(), qp);
  scatter(zp, model_.independentIndices(), qp);
}

void Kinematics::solveAcceleration(ConstVectorRef qp, ConstVectorRef zpp, VectorRef qpp) {
  model_.constraintJacobianDotTimesVelocity(q_, qp, velocityTerm_);
  rhs_.noalias() = -phiIndependent_.lazyProduct(zpp);
  rhs_ -= velocityTerm_;
  rhs_ += bDdot_;
  solveDependent(rhs_, delta_);
  scatter(delta_, model_.dependentIndices(), qpp);
  scatter(zpp, model_.independentIndices(), qpp);
}

void Kinematics::applyS(ConstVectorRef c, VectorRef out) {
  solveDependent(c, delta_);
  scatter(delta_, model_.dependentIndices(), out);
  fill(model_.independentIndices(), 0.0, out);
}

void Kinematics::applySTranspose(ConstVectorRef w, VectorRef out) {
  gather(w, model_.dependentIndices(), rhs_);
  if (lu_->dependent) {
    lu_->dependent->solveTransposed(rhs_.data());
    out = rhs_;
    return;
  }
  if (lu_->redundant) {
    lu_->redundant->solveTransposed(rhs_.data(), rhs_.data());
    out = rhs_;
    return;
  }
  lu_->lu.solveTransposedInPlace(rhs_);
  out = rhs_;
}

void Kinematics::applySToColumns(ConstMatrixRef c, MatrixRef out) {
  // One solve call for all columns (a few: f), entry by entry around it, as the columns are short
  // on the linkages, where column assignments cost more in dispatch than in copying.
  const auto& dep = model_.dependentIndices();
  const Eigen::Index m = c.rows();
  for (Eigen::Index start = 0; start < c.cols(); start += columns_.cols()) {
    const Eigen::Index count = std::min<Eigen::Index>(columns_.cols(), c.cols() - start);
    double* block = columns_.data();
    for (Eigen::Index j = 0; j < count; ++j) {
      const double* source = c.data() + (start + j) * c.outerStride();
      for (Eigen::Index r = 0; r < m; ++r) block[j * m + r] = source[r];
    }
    solveDependentColumns(block, count);
    for (Eigen::Index j = 0; j < count; ++j) {
      double* column = out.data() + (start + j) * out.outerStride();
      scatter(block + j * m, dep, column);
      fill(model_.independentIndices(), 0.0, column);
    }
  }
}

}  // namespace mbobs

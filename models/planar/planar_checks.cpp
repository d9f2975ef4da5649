// The checks a mechanism must pass once assembled: the independent coordinates match its
// mobility, as many constraints are redundant as the file declares, the position problem
// converges from the guess, and
// the mass matrix is positive definite on the constraint manifold (RᵀMR).
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "mbobs/kinematics.hpp"
#include "planar_model.hpp"

namespace mbobs::models::planar {
namespace {

std::string prefix(const Mechanism& m) {
  return (m.file.empty() ? std::string("mechanism") : m.file) + ": mechanism '" + m.name + "'";
}

std::string independentNames(const Mechanism& m) {
  const auto names = m.coordinateNames();
  std::string out;
  for (int q : m.independent) out += (out.empty() ? "" : ", ") + names[static_cast<std::size_t>(q)];
  return out;
}

void checkMobility(const PlanarModel& model, const Mechanism& m, const Eigen::VectorXd& q) {
  const int n = model.coordinateCount(), rows = model.constraintCount();
  Eigen::MatrixXd J(rows, n);
  model.constraintJacobian(q, J);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(J);
  lu.setThreshold(1e-10);
  const int rank = static_cast<int>(lu.rank());
  const int mobility = n - rank, f = static_cast<int>(m.independent.size());
  if (mobility != f)
    throw InputError(prefix(m) + ": /independent: " + std::to_string(f) + " independent coordinate" +
                     (f == 1 ? "" : "s") + " (" + independentNames(m) + ") but the mobility is " +
                     std::to_string(mobility) + " (" + std::to_string(n) + " coordinates, rank of Phi_q " +
                     std::to_string(rank) + " at the initial guess)");
  if (rows - rank != m.redundantConstraints)
    throw InputError(prefix(m) + ": /redundant_constraints: " + std::to_string(rows - rank) +
                     " redundant constraint(s) at the initial guess (rank of Phi_q " + std::to_string(rank) +
                     ", " + std::to_string(rows) + " constraints), " + std::to_string(m.redundantConstraints) +
                     " declared; remove the joints that repeat others, or declare them (\"redundant_constraints\": " +
                     std::to_string(rows - rank) + ") if they are meant");
}

Eigen::VectorXd solveInitialPosition(const PlanarModel& model, const Mechanism& m, const PlanarAssembly& a,
                                     Kinematics& kinematics) {
  Eigen::VectorXd q = model.initialPositionGuess();
  PositionSolveReport report;
  try {
    kinematics.setTime(0.0);
    report = kinematics.solvePosition(q);
  } catch (const NumericalError& e) {
    throw InputError(prefix(m) + ": the independent coordinates (" + independentNames(m) +
                     ") do not determine the others at the initial guess: " + e.what());
  }
  if (!report.converged && !(report.residualNorm < 1e-10)) {
    Eigen::VectorXd phi(model.constraintCount()), b(phi.size()), bDot(phi.size()), bDdot(phi.size());
    model.constraints(q, phi);
    model.drivingTerms(0.0, b, bDot, bDdot);
    Eigen::Index worst = 0;
    if (phi.allFinite()) (phi - b).cwiseAbs().maxCoeff(&worst);
    throw InputError(prefix(m) + ": the position problem does not converge from the initial guess (|Phi| = " +
                     std::to_string(report.residualNorm) + " after " + std::to_string(report.iterations) +
                     " iterations; largest residual in " + a.rowOwners[static_cast<std::size_t>(worst)] +
                     "): check the points' guess_m, the lengths and the independent coordinates' initial values");
  }
  return q;
}

void checkMass(const PlanarModel& model, const Mechanism& m, const Eigen::VectorXd& q, Kinematics& kinematics) {
  const int n = model.coordinateCount();
  kinematics.setConfiguration(q);
  const Eigen::MatrixXd R = kinematics.R();
  Eigen::MatrixXd M(n, n);
  model.massMatrix(q, M);
  const Eigen::MatrixXd reduced = R.transpose() * M * R;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(reduced);
  const double largest = std::max(eigen.eigenvalues().cwiseAbs().maxCoeff(), 1e-300);
  if (eigen.eigenvalues()[0] > 1e-12 * largest) return;
  Eigen::Index k = 0;
  eigen.eigenvectors().col(0).cwiseAbs().maxCoeff(&k);
  const auto names = m.coordinateNames();
  throw InputError(prefix(m) + ": the mass matrix is not positive definite on the constraint manifold "
                   "(reduced mass eigenvalue " + std::to_string(eigen.eigenvalues()[0]) +
                   "): motion of independent coordinate '" +
                   names[static_cast<std::size_t>(m.independent[static_cast<std::size_t>(k)])] +
                   "' moves no mass; give the bodies mass_kg (and inertia_kg_m2)");
}

}  // namespace

void checkMechanism(const PlanarModel& model, const Mechanism& m, const PlanarAssembly& a) {
  checkMobility(model, m, m.initialGuess());
  Kinematics kinematics(model);
  const Eigen::VectorXd q = solveInitialPosition(model, m, a, kinematics);
  checkMass(model, m, q, kinematics);
}

}  // namespace mbobs::models::planar

// ALI3-P on the sparse path (tangent matrix on the model's patterns, CHOLMOD, since these models
// declare symmetric K and C) gives the same trajectory as on the dense path (dense LU): on the
// linkages, which use the dense fallbacks of the sparse structure, and on the chains, which
// provide their own; and "auto" picks dense on the linkages. The vehicle's LU tangent:
// tests/vehicle/dynamics_test.cpp.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>
#include <utility>

#include "fourbar.hpp"
#include "mbobs/dynamics.hpp"
#include "mbobs/kinematics.hpp"
#include "mbobs/simulation.hpp"
#include "support/forwarding_model.hpp"
#ifdef MBOBS_HAVE_FIVEBAR
#include "fivebar.hpp"
#endif
#ifdef HAVE_MBOBS_MODEL_NBAR_CHAIN
#include "nbar_chain.hpp"
#endif
#ifdef HAVE_MBOBS_MODEL_PENDULUM_CHAIN
#include "pendulum_chain.hpp"
#endif

namespace {

// max over the stored rows of |q_a − q_b|, ALI3-P from `initial` for `duration` at Δt = 5 ms.
double maxDifference(const mbobs::Model& model, const mbobs::State& initialA, const std::string& a,
                     const mbobs::State& initialB, const std::string& b, double duration) {
  auto first = mbobs::makeFormulation(model, a);
  auto second = mbobs::makeFormulation(model, b);
  const auto x = mbobs::simulate(model, *first, initialA, duration, 5e-3);
  const auto y = mbobs::simulate(model, *second, initialB, duration, 5e-3);
  REQUIRE(x.size() == y.size());
  CHECK(x.nonConvergedSteps == 0);
  CHECK(y.nonConvergedSteps == 0);
  return (x.q - y.q).lpNorm<Eigen::Infinity>();
}

// A model that declares symmetric K and C (the sparse tangent then is a Cholesky factorization)
// has them, at its initial state and at a state moved off it.
void checkDeclaredSymmetry(const mbobs::Model& model, const mbobs::State& initial) {
  REQUIRE(model.hasSymmetricForceJacobians());
  const auto n = static_cast<Eigen::Index>(model.coordinateCount());
  Eigen::MatrixXd K(n, n), C(n, n);
  for (double shift : {0.0, 0.3}) {
    const Eigen::VectorXd q = initial.q.array() + shift;
    const Eigen::VectorXd qp = initial.qp.array() - shift;
    model.forceJacobians(q, qp, 0.1, K, C);
    CHECK((K - K.transpose()).lpNorm<Eigen::Infinity>() <= 1e-12 * (1.0 + K.lpNorm<Eigen::Infinity>()));
    CHECK((C - C.transpose()).lpNorm<Eigen::Infinity>() <= 1e-12 * (1.0 + C.lpNorm<Eigen::Infinity>()));
  }
}

// The two paths agree as closely as round-off lets a path agree with itself: within 1e-10 over
// a short horizon and 1e-9 over a long one, or, where the dynamics amplify round-off (the
// penalty system's conditioning, the linkages crossing their branch switches), no further apart
// than the dense path is from itself after a 1e-15 relative perturbation of q0, times 10.
// (Tightening the Newton tolerance from 1e-10 to 1e-12 does not bring them closer: the floor is
// round-off, not the iteration.)
void check(const mbobs::Model& model, double shortHorizon, double longHorizon) {
  mbobs::Kinematics kinematics(model);
  const auto initial = mbobs::initialState(model, kinematics);
  CHECK(mbobs::makeFormulation(model, "ali3p-dense")->name() == "ali3p");
  CHECK(mbobs::makeFormulation(model, "ali3p-sparse")->name() == "ali3p-sparse");
  const double early = maxDifference(model, initial, "ali3p-dense", initial, "ali3p-sparse", shortHorizon);
  const double late = maxDifference(model, initial, "ali3p-dense", initial, "ali3p-sparse", longHorizon);
  auto perturbed = initial;
  perturbed.q *= 1.0 + 1e-15;
  const double earlySensitivity = maxDifference(model, initial, "ali3p-dense", perturbed, "ali3p-dense", shortHorizon);
  const double sensitivity = maxDifference(model, initial, "ali3p-dense", perturbed, "ali3p-dense", longHorizon);
  WARN(model.name() << " (n = " << model.coordinateCount() << "): max |q_dense - q_sparse| = " << early
                    << " over " << shortHorizon << " s, " << late << " over " << longHorizon
                    << " s; dense against dense with q0 perturbed by 1e-15: " << earlySensitivity << " and "
                    << sensitivity);
  CHECK(early <= std::max(1e-10, 10.0 * earlySensitivity));
  CHECK(late <= std::max(1e-9, 10.0 * sensitivity));
  checkDeclaredSymmetry(model, initial);
}

}  // namespace

TEST_CASE("sparse path: ALI3-P gives the dense trajectory on the four-bar", "[formulations][sparse]") {
  mbobs::models::FourBarParameters parameters;
  parameters.damping = 2.0;  // C enters the tangent matrix too
  check(mbobs::models::FourBar(parameters), 0.25, 5.0);
  // "ali3p" chooses the dense path on a linkage.
  const mbobs::models::FourBar model;
  CHECK(mbobs::makeFormulation(model, "ali3p")->name() == "ali3p");
}

// A model's force pattern must list both triangles (the Cholesky tangent sums each pair once,
// the LU one stores both): a plugin's pattern with an entry but not its transpose is refused
// when the sparse path is built, naming the entry.
TEST_CASE("sparse path: a force pattern without its transpose, with an entry outside the matrix or with an entry twice is refused", "[formulations][sparse]") {
  // The four-bar with a force pattern of (4, 4) and one more entry.
  class ExtraForceEntry final : public mbobs_test::ForwardingModel {
  public:
    ExtraForceEntry(const mbobs::Model& inner, std::string name, int row, int col)
        : ForwardingModel(inner), name_(std::move(name)), row_(row), col_(col) {}
    std::string name() const override { return name_; }
    mbobs::SparsityPattern forceJacobianPattern() const override {
      mbobs::SparsityPattern p;
      p.rows = p.cols = coordinateCount();
      p.add(4, 4);
      p.add(row_, col_);
      return p;
    }

  private:
    std::string name_;
    int row_, col_;
  };
  const mbobs::models::FourBar fourbar;
  mbobs::Ali3pOptions sparse, dense;
  sparse.linearSolver = mbobs::LinearSolverChoice::sparse;
  dense.linearSolver = mbobs::LinearSolverChoice::dense;
  const ExtraForceEntry oneTriangle(fourbar, "one-triangle", 1, 3);  // (3, 1) left out
  CHECK_THROWS_WITH(mbobs::makeAli3p(oneTriangle, sparse),
                    "model 'one-triangle': the sparsity pattern of the force Jacobians has entry (1, 3) but not its "
                    "transpose: expected both triangles");
  // The dense path does not read the patterns.
  CHECK_NOTHROW(mbobs::makeAli3p(oneTriangle, dense));
  const ExtraForceEntry outside(fourbar, "outside-entry", 5, 0);  // row 5 of a 5×5 matrix
  CHECK_THROWS_WITH(mbobs::makeAli3p(outside, sparse),
                    "model 'outside-entry': the sparsity pattern of the force Jacobians has an entry outside the matrix");
  const ExtraForceEntry twice(fourbar, "entry-twice", 4, 4);
  CHECK_THROWS_WITH(mbobs::makeAli3p(twice, sparse),
                    "model 'entry-twice': the sparsity pattern of the force Jacobians has entry (4, 4) twice: expected "
                    "each entry once");
}

#ifdef MBOBS_HAVE_FIVEBAR
TEST_CASE("sparse path: ALI3-P gives the dense trajectory on the five-bar", "[formulations][sparse]") {
  check(mbobs::models::FiveBar(), 0.25, 5.0);
}
#endif

#ifdef HAVE_MBOBS_MODEL_NBAR_CHAIN
TEST_CASE("sparse path: ALI3-P gives the dense trajectory on the closed chain", "[formulations][sparse]") {
  check(mbobs::models::NBarChain(mbobs::models::NBarChainParameters(8)), 1.0, 5.0);
  check(mbobs::models::NBarChain(mbobs::models::NBarChainParameters(40)), 1.0, 2.0);
  // "ali3p" chooses the sparse path from N = 4 (n = 9 ≥ kSparseCoordinateThreshold = 7) and the
  // dense one for N = 2 (n = 5), where the dense kernels are as fast (docs/performance.md).
  const mbobs::models::NBarChain four{mbobs::models::NBarChainParameters(4)};
  CHECK(four.coordinateCount() >= mbobs::kSparseCoordinateThreshold);
  CHECK(mbobs::makeFormulation(four, "ali3p")->name() == "ali3p-sparse");
  const mbobs::models::NBarChain two{mbobs::models::NBarChainParameters(2)};
  CHECK(two.coordinateCount() < mbobs::kSparseCoordinateThreshold);
  CHECK(mbobs::makeFormulation(two, "ali3p")->name() == "ali3p");
}
#endif

#ifdef HAVE_MBOBS_MODEL_PENDULUM_CHAIN
TEST_CASE("sparse path: ALI3-P gives the dense trajectory on the pendulum chain", "[formulations][sparse]") {
  mbobs::models::PendulumChainParameters parameters(4);
  parameters.jointStiffness = 3.0;
  parameters.jointDamping = 0.2;
  check(mbobs::models::PendulumChain(parameters), 1.0, 3.0);
  // Below the threshold (one link, n = 3) "ali3p" stays dense even with a sparse structure.
  const mbobs::models::PendulumChain single{mbobs::models::PendulumChainParameters(1)};
  CHECK(mbobs::makeFormulation(single, "ali3p")->name() == "ali3p");
}
#endif

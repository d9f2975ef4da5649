#include "mbobs/index_ops.hpp"
#include "mbobs/kinematic_derivatives.hpp"
#include "sparse_evaluation.hpp"

namespace mbobs {

KinematicDerivatives::KinematicDerivatives(const Model& model, PositionSolverOptions options)
    : model_(model), kinematics_(model, options) {
  const int n = model.coordinateCount();
  const int m = model.constraintCount();
  const int f = model.dofCount();
  phiqDot_.resize(m, n);
  work_mn_.resize(m, n);
  work_mf_.resize(m, f);
  work_nf_.resize(n, f);
  cq_.resize(m, n);
  dqpDz_.resize(n, f);
  dqppDz_.resize(n, f);
  dqppDzp_.resize(n, f);
  c_.resize(m);
  Sc_.resize(n);
  zpp_.resize(f);
  work_n_.resize(n);
  seenColumns_.resize(static_cast<std::size_t>(n));
  if (kinematics_.usesSparsePath()) {
    sparse_ = std::make_unique<detail::SparseEvaluation>(model);
    dotValues_.resize(static_cast<Eigen::Index>(sparse_->jacobianPattern().size()));
    accelerationDotValues_.resize(dotValues_.size());
  }
}

namespace {
// out(r, :) += v·B(c, :) by plain loops: a row of a column-major block through Eigen costs
// several times its f multiply-adds when f is small, as on the linkages.
inline void addScaledRow(double v, const Eigen::MatrixXd& B, Eigen::Index c, MatrixRef out, Eigen::Index r) {
  const Eigen::Index f = B.cols(), bStride = B.outerStride(), outStride = out.outerStride();
  const double* source = B.data() + c;
  double* target = out.data() + r;
  for (Eigen::Index j = 0; j < f; ++j) target[j * outStride] += v * source[j * bStride];
}

// out(r, :) += Σ over the pattern entries (r, c) of scale·values[k]·B(c, :) (out m×f, B n×f): a
// product with a matrix that lives on the Jacobian's pattern, nnz·f multiply-adds.
void addPatternProduct(const SparsityPattern& pattern, const Eigen::VectorXd& values, double scale,
                       const Eigen::MatrixXd& B, Eigen::MatrixXd& out) {
  for (std::size_t k = 0; k < pattern.size(); ++k) {
    const double v = scale * values[static_cast<Eigen::Index>(k)];
    if (v != 0.0) addScaledRow(v, B, pattern.col[k], out, pattern.row[k]);
  }
}

}  // namespace

KinematicDerivatives::~KinematicDerivatives() = default;

void KinematicDerivatives::compute(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp,
                                   double t, const Eigen::MatrixXd* constraintJacobian) {
  computeVelocityLevel(q, qp, t, constraintJacobian);  // R, ∂q̇/∂z = −S Φ̇q R, and Φ̇q(q, q̇) for below
  velocityLevelOnly_ = false;
  const auto& R = kinematics_.R();
  // ∂q̈/∂ż = S c_q̇ R with c_q̇ = −2 Φ̇q
  dqppDzp_ = 2.0 * dqpDz_;
  // c = −Φ̇q q̇ + b̈ and c_q = −∂(Φ̇q q̇)/∂q. Column i of ∂q̈/∂z is
  //   −S Φ̇q(q, R_i) R z̈ + ∂(Sc)/∂q R_i − 2 S Φ̇q ∂q̇/∂z_i,  ∂(Sc)/∂q = S (c_q − Φ̇q(q, Sc)).
  // Φ̇q(q, a) b = Σ_jk ∂²Φ/∂q_j∂q_k a_k b_j is symmetric in a and b (a Hessian), so
  // Φ̇q(q, R_i) R z̈ = Φ̇q(q, R z̈) R_i, and all f columns are one product:
  //   ∂q̈/∂z = S [(c_q − Φ̇q(q, q̈)) R − 2 Φ̇q ∂q̇/∂z],  q̈ = R z̈ + S c,
  // f solves with Φd and two m×n evaluations, instead of n + 2f solves and f + 2 evaluations.
  model_.constraintJacobianDotTimesVelocity(q, qp, c_);
  c_ = kinematics_.drivingAcceleration() - c_;  // c = −Φ̇q q̇ + b̈
  kinematics_.applyS(c_, Sc_);
  gather(qpp, model_.independentIndices(), zpp_);
  work_n_.noalias() = R * zpp_;
  work_n_ += Sc_;  // q̈ with the given z̈
  model_.velocityTermJacobian(q, qp, cq_);
  if (sparse_) {
    // Every derivative of constraint i lives in the columns of the coordinates it depends on,
    // row i of Φq's pattern: c_q and Φ̇q(q, q̈) included, so the products run over the pattern
    // (nnz·f instead of m·n·f; the dense c_q is read there only).
    const auto& pattern = sparse_->jacobianPattern();
    sparse_->jacobianDot(q, work_n_, accelerationDotValues_);
    for (std::size_t k = 0; k < pattern.size(); ++k) {
      auto& value = accelerationDotValues_[static_cast<Eigen::Index>(k)];
      value = -cq_(pattern.row[k], pattern.col[k]) - value;  // c_q − Φ̇q(q, q̈)
    }
    work_mf_.setZero();
    addPatternProduct(pattern, accelerationDotValues_, 1.0, R, work_mf_);
    addPatternProduct(pattern, dotValues_, -2.0, dqpDz_, work_mf_);
  } else {
    model_.constraintJacobianDot(q, work_n_, work_mn_);
    work_mn_ = -cq_ - work_mn_;  // c_q − Φ̇q(q, q̈)
    work_mf_.noalias() = work_mn_ * R;
    work_mf_.noalias() -= 2.0 * phiqDot_ * dqpDz_;
  }
  kinematics_.applySToColumns(work_mf_, dqppDz_);
}

void KinematicDerivatives::computeVelocityLevel(ConstVectorRef q, ConstVectorRef qp, double t,
                                                const Eigen::MatrixXd* constraintJacobian) {
  velocityLevelOnly_ = true;
  kinematics_.setTime(t);
  if (constraintJacobian)
    kinematics_.setConfiguration(q, *constraintJacobian);
  else
    kinematics_.setConfiguration(q);
  const auto& R = kinematics_.R();
  // ∂q̇/∂z = −S Φ̇q R (compute() starts from here)
  if (sparse_) {
    sparse_->jacobianDot(q, qp, dotValues_);
    work_mf_.setZero();
    addPatternProduct(sparse_->jacobianPattern(), dotValues_, 1.0, R, work_mf_);
  } else {
    model_.constraintJacobianDot(q, qp, phiqDot_);
    // Φ̇q R by plain loops: the dense path serves the linkages (m ≤ 16, f ≤ 2), where Eigen's
    // product of dynamic matrices costs more in dispatch than in arithmetic.
    const Eigen::Index m = phiqDot_.rows(), n = phiqDot_.cols();
    for (Eigen::Index j = 0; j < R.cols(); ++j) {
      double* target = work_mf_.data() + j * m;
      for (Eigen::Index i = 0; i < m; ++i) target[i] = 0.0;
      for (Eigen::Index k = 0; k < n; ++k) {
        const double rkj = R(k, j);
        if (rkj == 0.0) continue;
        const double* column = phiqDot_.data() + k * m;
        for (Eigen::Index i = 0; i < m; ++i) target[i] += column[i] * rkj;
      }
    }
  }
  kinematics_.applySToColumns(work_mf_, dqpDz_);
  dqpDz_ = -dqpDz_;
}

void KinematicDerivatives::rColumnJacobian(int i, MatrixRef out) {
  model_.constraintJacobianDot(kinematics_.configuration(), kinematics_.R().col(i), work_mn_);
  kinematics_.applySToColumns(work_mn_, out);
  out = -out;
}

void KinematicDerivatives::independentJacobians(ConstMatrixRef hq, ConstMatrixRef hqp,
                                                ConstMatrixRef hqpp, MatrixRef hz, MatrixRef hzp,
                                                MatrixRef hzpp) {
  const auto& R = kinematics_.R();
  const bool accelerationLevel = !velocityLevelOnly_;
  const Eigen::Index n = R.rows(), f = R.cols();
  // Row by row: first the coordinates the sensor row sees (a few: those of the bodies it is
  // attached to), then each entry of the result as one sum over them, written once.
  for (Eigen::Index r = 0; r < hq.rows(); ++r) {
    int seen = 0;
    bool seesAcceleration = false;
    for (Eigen::Index k = 0; k < n; ++k) {
      const bool acceleration = hqpp(r, k) != 0.0;
      seesAcceleration = seesAcceleration || acceleration;
      if (acceleration || hq(r, k) != 0.0 || hqp(r, k) != 0.0) seenColumns_[static_cast<std::size_t>(seen++)] = static_cast<int>(k);
    }
    for (Eigen::Index j = 0; j < f; ++j) {
      const double* rColumn = R.data() + j * n;
      const double* velocityColumn = dqpDz_.data() + j * n;
      double byPosition = 0.0, byVelocity = 0.0, byAcceleration = 0.0;
      for (int t = 0; t < seen; ++t) {
        const int k = seenColumns_[static_cast<std::size_t>(t)];
        const double a = hq(r, k), b = hqp(r, k);
        byPosition += a * rColumn[k] + b * velocityColumn[k];
        byVelocity += b * rColumn[k];
      }
      if (seesAcceleration)
        for (int t = 0; t < seen; ++t) {
          const int k = seenColumns_[static_cast<std::size_t>(t)];
          const double c = hqpp(r, k);
          if (c == 0.0) continue;
          if (accelerationLevel) {
            byPosition += c * dqppDz_(k, j);
            byVelocity += c * dqppDzp_(k, j);
          }
          byAcceleration += c * rColumn[k];
        }
      hz(r, j) = byPosition;
      hzp(r, j) = byVelocity;
      hzpp(r, j) = byAcceleration;
    }
  }
}

}  // namespace mbobs

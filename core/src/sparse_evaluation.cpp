#include "sparse_evaluation.hpp"

namespace mbobs::detail {

namespace {
void pick(const SparsityPattern& pattern, const Eigen::MatrixXd& dense, VectorRef values) {
  for (std::size_t k = 0; k < pattern.size(); ++k)
    values[static_cast<Eigen::Index>(k)] = dense(pattern.row[k], pattern.col[k]);
}

void check(const SparsityPattern& p, int rows, int cols, const Model& model, const char* what) {
  if (p.rows != rows || p.cols != cols || p.row.size() != p.col.size())
    throw InputError("model '" + model.name() + "': the sparsity pattern of " + what +
                     " does not match the model's size");
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p.row[k] < 0 || p.row[k] >= rows || p.col[k] < 0 || p.col[k] >= cols)
      throw InputError("model '" + model.name() + "': the sparsity pattern of " + what +
                       " has an entry outside the matrix");
}
}  // namespace

SparseEvaluation::SparseEvaluation(const Model& model)
    : model_(model),
      native_(model.hasSparseStructure()),
      jacobian_(model.constraintJacobianPattern()),
      mass_(model.massMatrixPattern()),
      force_(model.forceJacobianPattern()) {
  const int n = model.coordinateCount();
  const int m = model.constraintCount();
  check(jacobian_, m, n, model, "the constraint Jacobian");
  check(mass_, n, n, model, "the mass matrix");
  check(force_, n, n, model, "the force Jacobians");
  if (!native_) {
    denseMN_.resize(m, n);
    denseNN_.resize(n, n);
    denseNN2_.resize(n, n);
  }
}

void SparseEvaluation::jacobian(ConstVectorRef q, VectorRef values) {
  if (native_) return model_.constraintJacobianValues(q, values);
  model_.constraintJacobian(q, denseMN_);
  pick(jacobian_, denseMN_, values);
}

void SparseEvaluation::jacobianDot(ConstVectorRef q, ConstVectorRef v, VectorRef values) {
  if (native_) return model_.constraintJacobianDotValues(q, v, values);
  model_.constraintJacobianDot(q, v, denseMN_);
  pick(jacobian_, denseMN_, values);
}

void SparseEvaluation::massMatrix(ConstVectorRef q, VectorRef values) {
  if (native_) return model_.massMatrixValues(q, values);
  model_.massMatrix(q, denseNN_);
  pick(mass_, denseNN_, values);
}

void SparseEvaluation::forceJacobians(ConstVectorRef q, ConstVectorRef qp, double t, VectorRef k,
                                      VectorRef c) {
  if (native_) return model_.forceJacobianValues(q, qp, t, k, c);
  model_.forceJacobians(q, qp, t, denseNN_, denseNN2_);
  pick(force_, denseNN_, k);
  pick(force_, denseNN2_, c);
}

}  // namespace mbobs::detail

// The defaults of Model's optional sparse structure: every entry is in the pattern and the
// values come from the dense methods. They allocate a dense temporary per call; the sparse
// path itself never calls them for a model without hasSparseStructure() (it keeps its own
// dense workspace, see sparse_evaluation.hpp), so they exist for completeness and for tests.
#include "mbobs/model.hpp"

namespace mbobs {

SparsityPattern SparsityPattern::dense(int rows, int cols) {
  SparsityPattern p;
  p.rows = rows;
  p.cols = cols;
  p.row.reserve(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  p.col.reserve(p.row.capacity());
  for (int c = 0; c < cols; ++c)
    for (int r = 0; r < rows; ++r) p.add(r, c);
  return p;
}

namespace {
void pick(const SparsityPattern& pattern, const Eigen::MatrixXd& dense, VectorRef values) {
  for (std::size_t k = 0; k < pattern.size(); ++k)
    values[static_cast<Eigen::Index>(k)] = dense(pattern.row[k], pattern.col[k]);
}
}  // namespace

SparsityPattern Model::constraintJacobianPattern() const {
  return SparsityPattern::dense(constraintCount(), coordinateCount());
}

SparsityPattern Model::massMatrixPattern() const {
  return SparsityPattern::dense(coordinateCount(), coordinateCount());
}

SparsityPattern Model::forceJacobianPattern() const {
  return SparsityPattern::dense(coordinateCount(), coordinateCount());
}

void Model::constraintJacobianValues(ConstVectorRef q, VectorRef values) const {
  Eigen::MatrixXd dense(constraintCount(), coordinateCount());
  constraintJacobian(q, dense);
  pick(constraintJacobianPattern(), dense, values);
}

void Model::constraintJacobianDotValues(ConstVectorRef q, ConstVectorRef v, VectorRef values) const {
  Eigen::MatrixXd dense(constraintCount(), coordinateCount());
  constraintJacobianDot(q, v, dense);
  pick(constraintJacobianPattern(), dense, values);
}

void Model::massMatrixValues(ConstVectorRef q, VectorRef values) const {
  Eigen::MatrixXd dense(coordinateCount(), coordinateCount());
  massMatrix(q, dense);
  pick(massMatrixPattern(), dense, values);
}

void Model::forceJacobianValues(ConstVectorRef q, ConstVectorRef qp, double t, VectorRef kValues,
                                VectorRef cValues) const {
  const int n = coordinateCount();
  Eigen::MatrixXd K(n, n), C(n, n);
  forceJacobians(q, qp, t, K, C);
  const auto pattern = forceJacobianPattern();
  pick(pattern, K, kValues);
  pick(pattern, C, cValues);
}

}  // namespace mbobs

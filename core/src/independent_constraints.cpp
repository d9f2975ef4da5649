#include "mbobs/independent_constraints.hpp"

#include <algorithm>

#include <Eigen/QR>

#include "mbobs/forwarding_model.hpp"
#include "mbobs/index_ops.hpp"

namespace mbobs {
namespace detail {

class IndependentConstraintRows final : public ForwardingModel {
public:
  IndependentConstraintRows(const Model& model, std::vector<int> rows)
      : ForwardingModel(model), rows_(std::move(rows)) {
    const int m = model.constraintCount(), n = model.coordinateCount();
    phi_.resize(m);
    bDot_.resize(m);
    bDdot_.resize(m);
    jacobian_.resize(m, n);
  }

  int constraintCount() const override { return static_cast<int>(rows_.size()); }
  void constraints(ConstVectorRef q, VectorRef phi) const override {
    inner().constraints(q, phi_);
    gather(phi_, rows_, phi);
  }
  void constraintJacobian(ConstVectorRef q, MatrixRef out) const override {
    inner().constraintJacobian(q, jacobian_);
    gatherRows(out);
  }
  void constraintJacobianDot(ConstVectorRef q, ConstVectorRef v, MatrixRef out) const override {
    inner().constraintJacobianDot(q, v, jacobian_);
    gatherRows(out);
  }
  void constraintJacobianDotTimesVelocity(ConstVectorRef q, ConstVectorRef qp, VectorRef out) const override {
    inner().constraintJacobianDotTimesVelocity(q, qp, phi_);
    gather(phi_, rows_, out);
  }
  void velocityTermJacobian(ConstVectorRef q, ConstVectorRef qp, MatrixRef out) const override {
    inner().velocityTermJacobian(q, qp, jacobian_);
    gatherRows(out);
  }
  void constraintVelocityJacobian(ConstVectorRef q, ConstVectorRef qp, MatrixRef out) const override {
    inner().constraintVelocityJacobian(q, qp, jacobian_);
    gatherRows(out);
  }
  void drivingTerms(double t, VectorRef b, VectorRef bDot, VectorRef bDdot) const override {
    inner().drivingTerms(t, phi_, bDot_, bDdot_);
    gather(phi_, rows_, b);
    gather(bDot_, rows_, bDot);
    gather(bDdot_, rows_, bDdot);
  }
  // The constraint patterns and values are those of the kept rows: the dense defaults, which
  // evaluate the methods above.
  bool hasSparseStructure() const override { return false; }
  SparsityPattern constraintJacobianPattern() const override { return Model::constraintJacobianPattern(); }
  void constraintJacobianValues(ConstVectorRef q, VectorRef values) const override {
    Model::constraintJacobianValues(q, values);
  }
  void constraintJacobianDotValues(ConstVectorRef q, ConstVectorRef v, VectorRef values) const override {
    Model::constraintJacobianDotValues(q, v, values);
  }

private:
  void gatherRows(MatrixRef out) const {
    for (Eigen::Index c = 0; c < jacobian_.cols(); ++c)
      for (std::size_t k = 0; k < rows_.size(); ++k)
        out(static_cast<Eigen::Index>(k), c) = jacobian_(rows_[k], c);
  }
  std::vector<int> rows_;
  mutable Eigen::VectorXd phi_, bDot_, bDdot_;
  mutable Eigen::MatrixXd jacobian_;
};

}  // namespace detail

std::unique_ptr<Model> withoutRedundantConstraints(const Model& model, ConstVectorRef q) {
  const int m = model.constraintCount(), n = model.coordinateCount(), rank = n - model.dofCount();
  if (m <= rank) return nullptr;
  Eigen::MatrixXd jacobian(m, n);
  model.constraintJacobian(q, jacobian);
  // Pivoted QR of Φqᵀ: its leading columns are the rows of Φq that span its row space.
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(jacobian.transpose());
  qr.setThreshold(1e-10);
  if (!jacobian.allFinite() || qr.rank() != rank)
    throw NumericalError("model '" + model.name() + "': the constraint Jacobian has rank " +
                         std::to_string(jacobian.allFinite() ? qr.rank() : 0) + " at the configuration given, expected " +
                         std::to_string(rank) + " (n − f) to choose the independent rows among its " +
                         std::to_string(m) + " (a singular configuration)");
  std::vector<int> rows(qr.colsPermutation().indices().data(), qr.colsPermutation().indices().data() + rank);
  std::sort(rows.begin(), rows.end());
  return std::make_unique<detail::IndependentConstraintRows>(model, std::move(rows));
}

const Model& independentConstraintsOf(const Model& model, ConstVectorRef q, std::unique_ptr<Model>& view) {
  view = withoutRedundantConstraints(model, q);
  return view ? *view : model;
}

}  // namespace mbobs

#pragma once
// A Model that forwards every method to another one, for tests that change one aspect of a
// model (its force Jacobians, a sparsity pattern) and keep the rest. The wrapped model must
// outlive it.
#include <memory>
#include <string>
#include <vector>

#include "mbobs/model.hpp"

namespace mbobs_test {

class ForwardingModel : public mbobs::Model {
public:
  explicit ForwardingModel(const mbobs::Model& inner) : inner_(inner) { setDependentIndices(); }

  std::string name() const override { return inner_.name(); }
  int coordinateCount() const override { return inner_.coordinateCount(); }
  int constraintCount() const override { return inner_.constraintCount(); }
  const std::vector<int>& independentIndices() const override { return inner_.independentIndices(); }
  std::vector<std::string> coordinateNames() const override { return inner_.coordinateNames(); }
  Eigen::VectorXd initialPositionGuess() const override { return inner_.initialPositionGuess(); }
  Eigen::VectorXd initialIndependentVelocity() const override { return inner_.initialIndependentVelocity(); }
  bool hasConstantMassMatrix() const override { return inner_.hasConstantMassMatrix(); }
  void massMatrix(mbobs::ConstVectorRef q, mbobs::MatrixRef M) const override { inner_.massMatrix(q, M); }
  void constraints(mbobs::ConstVectorRef q, mbobs::VectorRef phi) const override { inner_.constraints(q, phi); }
  void constraintJacobian(mbobs::ConstVectorRef q, mbobs::MatrixRef J) const override { inner_.constraintJacobian(q, J); }
  void constraintJacobianDot(mbobs::ConstVectorRef q, mbobs::ConstVectorRef v, mbobs::MatrixRef out) const override {
    inner_.constraintJacobianDot(q, v, out);
  }
  void constraintJacobianDotTimesVelocity(mbobs::ConstVectorRef q, mbobs::ConstVectorRef v,
                                          mbobs::VectorRef out) const override {
    inner_.constraintJacobianDotTimesVelocity(q, v, out);
  }
  void velocityTermJacobian(mbobs::ConstVectorRef q, mbobs::ConstVectorRef v, mbobs::MatrixRef out) const override {
    inner_.velocityTermJacobian(q, v, out);
  }
  void constraintVelocityJacobian(mbobs::ConstVectorRef q, mbobs::ConstVectorRef v, mbobs::MatrixRef out) const override {
    inner_.constraintVelocityJacobian(q, v, out);
  }
  bool hasDrivingConstraints() const override { return inner_.hasDrivingConstraints(); }
  void drivingTerms(double t, mbobs::VectorRef b, mbobs::VectorRef bDot, mbobs::VectorRef bDdot) const override {
    inner_.drivingTerms(t, b, bDot, bDdot);
  }
  std::vector<std::string> inputNames() const override { return inner_.inputNames(); }
  void inputs(double t, mbobs::VectorRef values) const override { inner_.inputs(t, values); }
  void forces(mbobs::ConstVectorRef q, mbobs::ConstVectorRef qp, double t, mbobs::VectorRef Q) const override {
    inner_.forces(q, qp, t, Q);
  }
  void forceJacobians(mbobs::ConstVectorRef q, mbobs::ConstVectorRef qp, double t, mbobs::MatrixRef K,
                      mbobs::MatrixRef C) const override {
    inner_.forceJacobians(q, qp, t, K, C);
  }
  bool hasSymmetricForceJacobians() const override { return inner_.hasSymmetricForceJacobians(); }
  double potentialEnergy(mbobs::ConstVectorRef q) const override { return inner_.potentialEnergy(q); }
  std::vector<mbobs::PlanarBody> planarBodies() const override { return inner_.planarBodies(); }
  std::vector<mbobs::SpatialBody> spatialBodies() const override { return inner_.spatialBodies(); }
  std::vector<std::string> outputNames() const override { return inner_.outputNames(); }
  void outputs(mbobs::ConstVectorRef q, mbobs::ConstVectorRef qp, mbobs::ConstVectorRef qpp, double t,
               mbobs::VectorRef values) const override {
    inner_.outputs(q, qp, qpp, t, values);
  }
  nlohmann::json parameters() const override { return inner_.parameters(); }
  std::unique_ptr<mbobs::Model> withErrors(const mbobs::ModelErrors& errors) const override {
    return inner_.withErrors(errors);
  }
  bool hasSparseStructure() const override { return inner_.hasSparseStructure(); }
  mbobs::SparsityPattern constraintJacobianPattern() const override { return inner_.constraintJacobianPattern(); }
  mbobs::SparsityPattern massMatrixPattern() const override { return inner_.massMatrixPattern(); }
  mbobs::SparsityPattern forceJacobianPattern() const override { return inner_.forceJacobianPattern(); }
  void constraintJacobianValues(mbobs::ConstVectorRef q, mbobs::VectorRef values) const override {
    inner_.constraintJacobianValues(q, values);
  }
  void constraintJacobianDotValues(mbobs::ConstVectorRef q, mbobs::ConstVectorRef v,
                                   mbobs::VectorRef values) const override {
    inner_.constraintJacobianDotValues(q, v, values);
  }
  void massMatrixValues(mbobs::ConstVectorRef q, mbobs::VectorRef values) const override {
    inner_.massMatrixValues(q, values);
  }
  void forceJacobianValues(mbobs::ConstVectorRef q, mbobs::ConstVectorRef qp, double t, mbobs::VectorRef kValues,
                           mbobs::VectorRef cValues) const override {
    inner_.forceJacobianValues(q, qp, t, kValues, cValues);
  }

protected:
  const mbobs::Model& inner() const { return inner_; }

private:
  const mbobs::Model& inner_;
};

}  // namespace mbobs_test

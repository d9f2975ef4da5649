#pragma once
/// A Model that forwards every method to another one: the base of a model that changes one
/// aspect of another (its constraint rows, its force Jacobians, a sparsity pattern) and keeps
/// the rest. The wrapped model must outlive it.
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mbobs/model.hpp"

namespace mbobs {

class ForwardingModel : public Model {
public:
  explicit ForwardingModel(const Model& inner) : inner_(inner) { setDependentIndices(); }

  std::string name() const override { return inner_.name(); }
  int coordinateCount() const override { return inner_.coordinateCount(); }
  int constraintCount() const override { return inner_.constraintCount(); }
  const std::vector<int>& independentIndices() const override { return inner_.independentIndices(); }
  std::vector<std::string> coordinateNames() const override { return inner_.coordinateNames(); }
  Eigen::VectorXd initialPositionGuess() const override { return inner_.initialPositionGuess(); }
  Eigen::VectorXd initialIndependentVelocity() const override { return inner_.initialIndependentVelocity(); }
  bool hasConstantMassMatrix() const override { return inner_.hasConstantMassMatrix(); }
  void massMatrix(ConstVectorRef q, MatrixRef M) const override { inner_.massMatrix(q, M); }
  void constraints(ConstVectorRef q, VectorRef phi) const override { inner_.constraints(q, phi); }
  void constraintJacobian(ConstVectorRef q, MatrixRef J) const override { inner_.constraintJacobian(q, J); }
  void constraintJacobianDot(ConstVectorRef q, ConstVectorRef v, MatrixRef out) const override {
    inner_.constraintJacobianDot(q, v, out);
  }
  void constraintJacobianDotTimesVelocity(ConstVectorRef q, ConstVectorRef v,
                                          VectorRef out) const override {
    inner_.constraintJacobianDotTimesVelocity(q, v, out);
  }
  void velocityTermJacobian(ConstVectorRef q, ConstVectorRef v, MatrixRef out) const override {
    inner_.velocityTermJacobian(q, v, out);
  }
  void constraintVelocityJacobian(ConstVectorRef q, ConstVectorRef v, MatrixRef out) const override {
    inner_.constraintVelocityJacobian(q, v, out);
  }
  bool hasDrivingConstraints() const override { return inner_.hasDrivingConstraints(); }
  void drivingTerms(double t, VectorRef b, VectorRef bDot, VectorRef bDdot) const override {
    inner_.drivingTerms(t, b, bDot, bDdot);
  }
  std::vector<std::string> inputNames() const override { return inner_.inputNames(); }
  void inputs(double t, VectorRef values) const override { inner_.inputs(t, values); }
  void forces(ConstVectorRef q, ConstVectorRef qp, double t, VectorRef Q) const override {
    inner_.forces(q, qp, t, Q);
  }
  void forceJacobians(ConstVectorRef q, ConstVectorRef qp, double t, MatrixRef K,
                      MatrixRef C) const override {
    inner_.forceJacobians(q, qp, t, K, C);
  }
  bool hasSymmetricForceJacobians() const override { return inner_.hasSymmetricForceJacobians(); }
  double potentialEnergy(ConstVectorRef q) const override { return inner_.potentialEnergy(q); }
  std::vector<PlanarBody> planarBodies() const override { return inner_.planarBodies(); }
  std::vector<SpatialBody> spatialBodies() const override { return inner_.spatialBodies(); }
  std::vector<std::string> outputNames() const override { return inner_.outputNames(); }
  void outputs(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, double t,
               VectorRef values) const override {
    inner_.outputs(q, qp, qpp, t, values);
  }
  nlohmann::json parameters() const override { return inner_.parameters(); }
  std::unique_ptr<Model> withErrors(const ModelErrors& errors) const override {
    return inner_.withErrors(errors);
  }
  bool hasSparseStructure() const override { return inner_.hasSparseStructure(); }
  SparsityPattern constraintJacobianPattern() const override { return inner_.constraintJacobianPattern(); }
  SparsityPattern massMatrixPattern() const override { return inner_.massMatrixPattern(); }
  SparsityPattern forceJacobianPattern() const override { return inner_.forceJacobianPattern(); }
  void constraintJacobianValues(ConstVectorRef q, VectorRef values) const override {
    inner_.constraintJacobianValues(q, values);
  }
  void constraintJacobianDotValues(ConstVectorRef q, ConstVectorRef v,
                                   VectorRef values) const override {
    inner_.constraintJacobianDotValues(q, v, values);
  }
  void massMatrixValues(ConstVectorRef q, VectorRef values) const override {
    inner_.massMatrixValues(q, values);
  }
  void forceJacobianValues(ConstVectorRef q, ConstVectorRef qp, double t, VectorRef kValues,
                           VectorRef cValues) const override {
    inner_.forceJacobianValues(q, qp, t, kValues, cValues);
  }

protected:
  const Model& inner() const { return inner_; }

private:
  const Model& inner_;
};

}  // namespace mbobs

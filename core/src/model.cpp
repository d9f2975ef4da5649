#include "mbobs/model.hpp"

#include <algorithm>

namespace mbobs {

Model::~Model() = default;

const std::vector<int>& Model::dependentIndices() const { return dependentIndices_; }

void Model::setDependentIndices() {
  dependentIndices_.clear();
  const auto& independent = independentIndices();
  for (int i = 0; i < coordinateCount(); ++i)
    if (std::find(independent.begin(), independent.end(), i) == independent.end())
      dependentIndices_.push_back(i);
}

void Model::drivingTerms(double, VectorRef b, VectorRef bDot, VectorRef bDdot) const {
  b.setZero();
  bDot.setZero();
  bDdot.setZero();
}

double Model::kineticEnergy(ConstVectorRef q, ConstVectorRef qp) const {
  Eigen::MatrixXd M(coordinateCount(), coordinateCount());
  massMatrix(q, M);
  return 0.5 * qp.dot(M * qp);
}

PlanarBody Model::planarBody(const std::string& bodyName) const {
  const auto bodies = planarBodies();
  std::string names;
  for (const auto& body : bodies) {
    if (body.name == bodyName) return body;
    names += (names.empty() ? "" : ", ") + body.name;
  }
  throw InputError("model '" + name() + "' has no body '" + bodyName + "'; bodies: " +
                   (names.empty() ? "(none)" : names));
}

}  // namespace mbobs

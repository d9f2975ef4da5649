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

SpatialBody Model::spatialBody(const std::string& bodyName) const {
  const auto bodies = spatialBodies();
  std::string names;
  for (const auto& body : bodies) {
    if (body.name == bodyName) return body;
    names += (names.empty() ? "" : ", ") + body.name;
  }
  throw InputError("model '" + name() + "' has no spatial body '" + bodyName + "'; spatial bodies: " +
                   (names.empty() ? "(none)" : names));
}

int Model::coordinateIndex(const std::string& coordinate) const {
  const auto names = coordinateNames();
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == coordinate) return static_cast<int>(i);
    list += (list.empty() ? "" : ", ") + names[i];
  }
  throw InputError("model '" + name() + "' has no coordinate '" + coordinate + "'; coordinates: " +
                   (list.empty() ? "(none)" : list));
}

void Model::inputs(double, VectorRef values) const {
  if (values.size() != 0)
    throw InputError("model '" + name() + "' has no inputs, asked for " + std::to_string(values.size()));
}

void Model::outputs(ConstVectorRef, ConstVectorRef, ConstVectorRef, double, VectorRef values) const {
  if (values.size() != 0)
    throw InputError("model '" + name() + "' has no outputs, asked for " + std::to_string(values.size()));
}

}  // namespace mbobs

#include "sensor_support.hpp"

#include <cmath>

#include "planar_point.hpp"

namespace mbobs::sensors {
namespace {
std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "(none)" : out;
}
std::vector<std::string> bodyNames(const Model& model) {
  std::vector<std::string> names;
  for (const auto& body : model.planarBodies()) names.push_back(body.name);
  return names;
}
std::string suggestion(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string nearest = JsonReader::nearest(word, candidates);
  return nearest.empty() ? std::string() : "; did you mean '" + nearest + "'?";
}
}  // namespace

std::string bodyList(const Model& model) { return joined(bodyNames(model)); }
std::string coordinateList(const Model& model) { return joined(model.coordinateNames()); }

std::string sensorLabel(const std::string& plugin, const nlohmann::json& parameters) {
  if (parameters.is_object()) {
    const auto it = parameters.find("attach");
    if (it != parameters.end() && it->is_string()) return plugin + ":" + it->get<std::string>();
  }
  return plugin;
}

std::string sensorLocation(const std::string& label) { return "sensor '" + label + "'"; }

CommonSensorParameters readCommonParameters(JsonReader& reader, double defaultSigma,
                                            const std::string& attachHint) {
  CommonSensorParameters p;
  if (!reader.has("attach"))
    throw InputError(reader.locationOf("attach") + ": missing required key (" + attachHint + ")");
  p.attach = reader.string("attach", "");
  if (p.attach.empty())
    throw InputError(reader.locationOf("attach") + ": must not be empty (" + attachHint + ")");
  p.sigma = reader.nonNegativeNumber("sigma", defaultSigma);
  p.periodSeconds = reader.nonNegativeNumber("period_s", 0.0);
  return p;
}

PlanarBody findBody(const Model& model, const std::string& attach, const std::string& location) {
  try {
    return model.planarBody(attach);
  } catch (const InputError& e) {
    throw InputError(location + "/attach: " + e.what() + suggestion(attach, bodyNames(model)));
  }
}

int findCoordinate(const Model& model, const std::string& attach, const std::string& location) {
  const auto coordinates = model.coordinateNames();
  for (std::size_t i = 0; i < coordinates.size(); ++i)
    if (coordinates[i] == attach) return static_cast<int>(i);
  const auto bodies = model.planarBodies();
  for (const auto& body : bodies) {
    if (body.name != attach) continue;
    if (body.angleIndex < 0)
      throw InputError(location + "/attach: body '" + attach + "' of model '" + model.name() +
                       "' has no angle coordinate; give a coordinate (" + joined(coordinates) +
                       ") or use the angle sensor");
    return body.angleIndex;
  }
  std::vector<std::string> candidates = coordinates;
  const auto names = bodyNames(model);
  candidates.insert(candidates.end(), names.begin(), names.end());
  throw InputError(location + "/attach: model '" + model.name() + "' has no coordinate or body '" +
                   attach + "'; coordinates: " + joined(coordinates) + "; bodies: " +
                   joined(names) + suggestion(attach, candidates));
}

void PlanarSegment::checkIndices(int n, const std::string& who) const {
  for (const PlanarPoint* p : {&first, &second}) {
    if (p->fixed) continue;
    if (p->xIndex < 0 || p->xIndex >= n || p->yIndex < 0 || p->yIndex >= n)
      throw InputError(who + ": body point indices (" + std::to_string(p->xIndex) + ", " +
                       std::to_string(p->yIndex) + ") outside the model's " + std::to_string(n) +
                       " coordinates");
  }
}

double checkedSquaredLength(const Eigen::Vector2d& d, const std::string& who) {
  const double L2 = d.squaredNorm();
  if (!(L2 > 0.0) || !std::isfinite(L2))
    throw NumericalError(who + ": the body's two points coincide or are not finite (L^2 = " +
                         std::to_string(L2) + ")");
  return L2;
}

void checkStateSizes(const std::string& who, int n, ConstVectorRef q, ConstVectorRef qp,
                     ConstVectorRef qpp) {
  if (q.size() != n || qp.size() != n || qpp.size() != n)
    throw Error(who + ": expected q, qp, qpp of size " + std::to_string(n) + ", got " +
                     std::to_string(q.size()) + ", " + std::to_string(qp.size()) + ", " +
                     std::to_string(qpp.size()));
}

void checkOutputSize(const std::string& who, int rows, const VectorRef& y) {
  if (y.size() != rows)
    throw Error(who + ": expected an output of size " + std::to_string(rows) + ", got " +
                     std::to_string(y.size()));
}

void checkJacobianShapes(const std::string& who, int rows, int n, const MatrixRef& hq,
                         const MatrixRef& hqp, const MatrixRef& hqpp) {
  for (const MatrixRef* m : {&hq, &hqp, &hqpp})
    if (m->rows() != rows || m->cols() != n)
      throw Error(who + ": expected Jacobians of " + std::to_string(rows) + "x" +
                       std::to_string(n) + ", got " + std::to_string(m->rows()) + "x" +
                       std::to_string(m->cols()));
}

void zeroJacobians(MatrixRef hq, MatrixRef hqp, MatrixRef hqpp) {
  // Row by row along the strided rows: a sensor has 1 to 3 of them, and column by column the
  // compiler makes each column's few entries a call to memset.
  for (MatrixRef* m : {&hq, &hqp, &hqpp}) {
    double* data = m->data();
    const Eigen::Index stride = m->outerStride(), cols = m->cols();
    for (Eigen::Index i = 0; i < m->rows(); ++i)
      for (Eigen::Index j = 0; j < cols; ++j) data[j * stride + i] = 0.0;
  }
}

}  // namespace mbobs::sensors

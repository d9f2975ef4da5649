#pragma once
/// Parameter handling shared by the sensor plugins: the label "plugin:attach" used as the
/// sensor's name and as the location of every error message, the common keys
/// ("attach", "sigma", "period_s"), the lookup of a body or coordinate by name, and the
/// argument-size checks of measure()/jacobians().
#include <string>

#include <nlohmann/json.hpp>

#include "mbobs/json_reader.hpp"
#include "mbobs/model.hpp"

namespace mbobs::sensors {

/// "plugin:attach" if parameters["attach"] is a string, else "plugin".
std::string sensorLabel(const std::string& plugin, const nlohmann::json& parameters);
/// The JsonReader location of a sensor's parameters: "sensor 'gyroscope:coupler'".
std::string sensorLocation(const std::string& label);

/// The keys every sensor has.
struct CommonSensorParameters {
  std::string attach;        ///< body or coordinate name (required)
  double sigma = 0.0;        ///< noise standard deviation, in the sensor's unit (≥ 0)
  double periodSeconds = 0;  ///< sampling period, 0 = every step (≥ 0)
};
/// Reads "attach" (required string), "sigma" (≥ 0, default defaultSigma) and "period_s"
/// (≥ 0, default 0). `attachHint` is appended to the message when "attach" is missing.
CommonSensorParameters readCommonParameters(JsonReader& reader, double defaultSigma,
                                            const std::string& attachHint);

/// "crank, coupler, rocker": the model's body names, for messages.
std::string bodyList(const Model& model);
/// "x1, y1, x2, y2, theta": the model's coordinate names, for messages.
std::string coordinateList(const Model& model);

/// The body called `attach`; InputError (prefixed with location + "/attach", with the bodies
/// and the nearest name) if the model has none of that name.
PlanarBody findBody(const Model& model, const std::string& attach, const std::string& location);
/// A coordinate index: `attach` is a coordinate name (Model::coordinateNames) or a body whose
/// angle is a coordinate (PlanarBody::angleIndex). InputError otherwise.
int findCoordinate(const Model& model, const std::string& attach, const std::string& location);

/// Argument checks of measure()/jacobians(): a mismatch is a caller's bug, reported as
/// mbobs::Error naming `who`. They allocate only when they throw.
/// Throws unless q, q̇, q̈ all have n entries.
void checkStateSizes(const std::string& who, int n, ConstVectorRef q, ConstVectorRef qp,
                     ConstVectorRef qpp);
/// Throws unless y has `rows` entries.
void checkOutputSize(const std::string& who, int rows, const VectorRef& y);
/// Throws unless hq, hqp, hqpp are all rows × n.
void checkJacobianShapes(const std::string& who, int rows, int n, const MatrixRef& hq,
                         const MatrixRef& hqp, const MatrixRef& hqpp);
/// Sets the three Jacobian blocks to zero. (A sensor's rows are a few rows of the set's
/// column-major matrices, strided by the channel count: Eigen's setZero on them fills column by
/// column, several times the cost of these loops on a vehicle's 47 coordinates.)
void zeroJacobians(MatrixRef hq, MatrixRef hqp, MatrixRef hqpp);

}  // namespace mbobs::sensors

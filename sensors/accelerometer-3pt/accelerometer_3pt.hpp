#pragma once
/// Three-point accelerometer (the toolbox's mbeSensorAccelerometer3pt): the acceleration of a
/// moving point p3 projected on the direction of a body segment, in m/s²,
///
///   h = p̈3 · u1,   u1 = (p2 − p1)/L,   L = |p2 − p1|,
///
/// with p1 → p2 the first and second points of the body named by "attach" and p3 the point
/// "point" ("first" or "second", default "second") of the body "point_body" (default the attached
/// body). No gravity term: it reads the kinematic acceleration, as the toolbox's sensor does.
/// Depends on q and q̈. Parameters also: "sigma" (m/s², default 5.637583e-2), "period_s"
/// (default 0 = every step), "jacobian": "exact" (default) or "reference".
///
/// The toolbox's Jacobian takes ∂u1/∂p2 = −∂u1/∂p1 as I/L² instead of (I − u1u1ᵀ)/L, so its
/// ∂h/∂q is wrong (docs/sensors.md); "reference" reproduces it for comparisons with the toolbox,
/// measure() is the same in both.
#include <string>

#include <nlohmann/json.hpp>

#include "mbobs/sensor.hpp"
#include "planar_point.hpp"

namespace mbobs::sensors {

class Accelerometer3pt final : public Sensor {
public:
  static constexpr const char* pluginName = "accelerometer_3pt";
  static constexpr double defaultSigma = 5.637583e-2;  ///< m/s² (the toolbox's accelerometers)

  /// Position-gradient rule of the Jacobian, chosen once at construction.
  using DirectionGradient = Eigen::Vector2d (*)(const Eigen::Vector2d& u1, double L,
                                                const Eigen::Vector2d& a3);

  Accelerometer3pt(const Model& model, const nlohmann::json& parameters);

  std::string name() const override { return name_; }
  int dimension() const override { return 1; }
  std::string unit() const override { return "m/s^2"; }
  void measure(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp,
               VectorRef y) const override;
  void jacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, MatrixRef hq,
                 MatrixRef hqp, MatrixRef hqpp) const override;
  bool dependsOnAcceleration() const override { return true; }

  bool referenceJacobian() const { return referenceJacobian_; }

private:
  struct Setup;
  static Setup readSetup(const Model& model, const nlohmann::json& parameters);
  explicit Accelerometer3pt(Setup setup);

  std::string name_;
  PlanarSegment direction_;  ///< p1 → p2
  PlanarPoint measured_;     ///< p3 (moving)
  int n_;
  bool referenceJacobian_;
  DirectionGradient directionGradient_;
};

}  // namespace mbobs::sensors

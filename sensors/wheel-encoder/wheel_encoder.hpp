#pragma once
/// Hall-effect wheel angle sensor: a pulse counter on a toothed ring with N teeth
/// ("pulses_per_revolution", default 48, the order of an ABS tone wheel), reading the wheel's
/// rotation angle θ, a named coordinate of the model ("attach", e.g. "wheel_angle_rl", found
/// with Model::coordinateIndex), in rad, not wrapped.
///
///   h = θ − Δ/2,   ∂h/∂q = e_kᵀ,   ∂h/∂q̇ = ∂h/∂q̈ = 0,   Δ = 2π/N.
///
/// The device counts edges: its reading is the angle rounded down to a whole number of pulses,
/// floor(θ/Δ)·Δ (also for negative angles: the count falls when the wheel turns back). Over a
/// turning wheel the angle's phase within a pulse is uniform, so the reading is Δ/2 below θ on
/// average with a uniform error of variance Δ²/12 (Widrow & Kollár, "Quantization Noise",
/// Cambridge 2008, ch. 4): h is that mean, θ − Δ/2, and "sigma" defaults to Δ/√12 (0.0378 rad for
/// N = 48). With h = θ a filter estimated every wheel angle half a pulse (0.065 rad) back and
/// was sure of it (NEES 694 for 14 states on the car park, 38 with the mean). finishReading()
/// turns h plus noise into the device's count: floor((y + Δ/2)/Δ)·Δ. Parameters: "attach" (coordinate, required),
/// "pulses_per_revolution" (integer, 1..100000), "sigma" (rad, ≥ 0), "period_s" (default 0.01
/// = 100 Hz). See docs/sensors.md.
#include <string>

#include <nlohmann/json.hpp>

#include "mbobs/sensor.hpp"

namespace mbobs::sensors {

class WheelEncoder final : public Sensor {
public:
  static constexpr const char* pluginName = "wheel_encoder";
  static constexpr int defaultPulsesPerRevolution = 48;
  static constexpr int maxPulsesPerRevolution = 100000;
  static constexpr double defaultPeriod = 0.01;  ///< s (100 Hz)

  WheelEncoder(const Model& model, const nlohmann::json& parameters);

  std::string name() const override { return name_; }
  int dimension() const override { return 1; }
  std::string unit() const override { return "rad"; }
  void measure(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp,
               VectorRef y) const override;
  void jacobians(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, MatrixRef hq,
                 MatrixRef hqp, MatrixRef hqpp) const override;
  /// y ← floor((y + Δ/2)/Δ)·Δ: from h's space (θ − Δ/2, plus noise) to the pulse count times Δ;
  /// `available` is left as it is.
  void finishReading(VectorRef y,
                     Eigen::Ref<Eigen::Array<bool, Eigen::Dynamic, 1>> available) const override;

  int coordinateIndex() const { return index_; }         ///< k in q (0-based)
  int pulsesPerRevolution() const { return pulses_; }    ///< N
  double quantum() const { return quantum_; }            ///< Δ = 2π/N (rad)

private:
  struct Setup;
  static Setup readSetup(const Model& model, const nlohmann::json& parameters);
  explicit WheelEncoder(Setup setup);

  std::string name_;
  int index_;
  int n_;
  int pulses_;
  double quantum_;
};

}  // namespace mbobs::sensors

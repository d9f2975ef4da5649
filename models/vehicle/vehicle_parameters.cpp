#include "vehicle_parameters.hpp"

#include <cmath>
#include <cstdio>

#include "mbobs/error.hpp"
#include "mbobs/json_reader.hpp"
#include "maneuver.hpp"
#include "vehicle_parameter_declarations.hpp"

namespace mbobs::vehicle {
namespace {

std::string text(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", x);
  return buffer;
}

// One number for both axles, or [front, rear].
std::array<double, 2> perAxle(JsonReader& r, const std::string& key, const std::array<double, 2>& fallback) {
  if (!r.has(key)) return fallback;
  const nlohmann::json& raw = r.value(key);
  if (raw.is_number() && std::isfinite(raw.get<double>())) return {raw.get<double>(), raw.get<double>()};
  if (raw.is_array() && raw.size() == 2 && raw[0].is_number() && raw[1].is_number() &&
      std::isfinite(raw[0].get<double>()) && std::isfinite(raw[1].get<double>()))
    return {raw[0].get<double>(), raw[1].get<double>()};
  throw InputError(r.locationOf(key) + ": expected a number or [front, rear], got " + raw.dump());
}

template <std::size_t N>
std::array<double, N> fixedArray(JsonReader& r, const std::string& key, const std::array<double, N>& fallback) {
  const auto values = r.numbers(key, std::vector<double>(fallback.begin(), fallback.end()), N);
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = values[i];
  return out;
}

void requirePositive(JsonReader& r, const std::string& key, const std::array<double, 2>& v) {
  for (double x : v)
    if (!(x > 0.0)) throw InputError(r.locationOf(key) + ": expected positive values, got " + text(x));
}

void requireNonNegative(JsonReader& r, const std::string& key, const std::array<double, 2>& v) {
  for (double x : v)
    if (!(x >= 0.0)) throw InputError(r.locationOf(key) + ": expected non-negative values, got " + text(x));
}

const nlohmann::json& objectValue(JsonReader& r, const std::string& key) {
  const nlohmann::json& v = r.value(key);
  if (!v.is_object()) throw InputError(r.locationOf(key) + ": expected an object, got " + v.dump());
  return v;
}

/// The chassis: mass, inertia, wheelbase and CG position.
void readBody(JsonReader& r, VehicleParameters& p) {
  p.chassisMass = r.positiveNumber("chassis_mass_kg", p.chassisMass);
  p.chassisInertia = fixedArray(r, "chassis_inertia_kg_m2", p.chassisInertia);
  {
    const auto& I = p.chassisInertia;
    for (double x : I)
      if (!(x > 0.0))
        throw InputError(r.locationOf("chassis_inertia_kg_m2") + ": expected positive moments, got " + text(x));
    // The second moments ∫x² dm = (Iyy + Izz − Ixx)/2 etc. must be positive (a real body).
    if (!(I[1] + I[2] > I[0] && I[0] + I[2] > I[1] && I[0] + I[1] > I[2]))
      throw InputError(r.locationOf("chassis_inertia_kg_m2") +
                       ": the moments of a real body satisfy the triangle inequalities "
                       "(Ixx < Iyy + Izz, ...)");
  }
  p.chassisProducts = fixedArray(r, "chassis_inertia_products_kg_m2", p.chassisProducts);
  p.wheelbase = r.positiveNumber("wheelbase_m", p.wheelbase);
  p.cgToFrontAxle = r.positiveNumber("cg_to_front_axle_m", p.cgToFrontAxle);
  if (!(p.cgToFrontAxle < p.wheelbase))
    throw InputError(r.locationOf("cg_to_front_axle_m") + ": expected less than the wheelbase (" +
                     text(p.wheelbase) + " m), got " + text(p.cgToFrontAxle));
}

/// Track, CG height, wheels and suspension.
void readWheelsAndSuspension(JsonReader& r, VehicleParameters& p) {
  p.track = perAxle(r, "track_m", p.track);
  requirePositive(r, "track_m", p.track);
  p.cgHeight = r.positiveNumber("cg_height_m", p.cgHeight);
  p.wheelRadius = perAxle(r, "wheel_radius_m", p.wheelRadius);
  requirePositive(r, "wheel_radius_m", p.wheelRadius);
  p.wheelMass = r.positiveNumber("wheel_mass_kg", p.wheelMass);
  p.wheelSpinInertia = r.positiveNumber("wheel_spin_inertia_kg_m2", p.wheelSpinInertia);
  p.wheelTransverseInertia = r.positiveNumber("wheel_transverse_inertia_kg_m2", p.wheelTransverseInertia);
  p.suspensionStiffness = perAxle(r, "suspension_stiffness_N_m", p.suspensionStiffness);
  requirePositive(r, "suspension_stiffness_N_m", p.suspensionStiffness);
  p.suspensionDamping = perAxle(r, "suspension_damping_N_s_m", p.suspensionDamping);
  requireNonNegative(r, "suspension_damping_N_s_m", p.suspensionDamping);
  if (r.has("suspension_preload_N")) {
    p.preloadGiven = true;
    p.suspensionPreload = perAxle(r, "suspension_preload_N", p.suspensionPreload);
  }
}

/// The tyres' radial spring and damper, their force models, slip and rolling resistance.
void readTyres(JsonReader& r, VehicleParameters& p) {
  p.tyreRadialStiffness = r.positiveNumber("tyre_radial_stiffness_N_m", p.tyreRadialStiffness);
  p.tyreRadialDamping = r.nonNegativeNumber("tyre_radial_damping_N_s_m", p.tyreRadialDamping);
  if (r.has("tyre")) p.tyre = objectValue(r, "tyre");
  if (r.has("tyre_rear")) p.tyreRear = objectValue(r, "tyre_rear");
  p.slipLowSpeed = r.positiveNumber("slip_low_speed_m_s", p.slipLowSpeed);
  p.rollingResistance = r.nonNegativeNumber("rolling_resistance_coefficient", p.rollingResistance);
}

/// Brakes, the drive's split and the feed-forward's slip limit.
void readBrakesAndDrive(JsonReader& r, VehicleParameters& p) {
  p.brakePadFriction = r.nonNegativeNumber("brake_pad_friction", p.brakePadFriction);
  p.brakePistonArea = r.nonNegativeNumber("brake_piston_area_m2", p.brakePistonArea);
  p.brakeDiscRadius = r.nonNegativeNumber("brake_disc_radius_m", p.brakeDiscRadius);
  p.brakeFrontShare = r.nonNegativeNumber("brake_front_share", p.brakeFrontShare);
  if (p.brakeFrontShare > 1.0)
    throw InputError(r.locationOf("brake_front_share") + ": expected a fraction from 0 to 1, got " +
                     text(p.brakeFrontShare));
  p.driveFrontShare = r.nonNegativeNumber("drive_front_share", p.driveFrontShare);
  if (p.driveFrontShare > 1.0)
    throw InputError(r.locationOf("drive_front_share") + ": expected a fraction from 0 to 1, got " +
                     text(p.driveFrontShare));
  p.feedforwardSlipLimit = r.nonNegativeNumber("feedforward_slip_limit", p.feedforwardSlipLimit);
  p.wheelSpeedRegularization = r.positiveNumber("wheel_speed_regularization_rad_s", p.wheelSpeedRegularization);
}

/// Air, gravity, steering, the maneuver, the terrain and the initial state.
void readSurroundingsAndStart(JsonReader& r, VehicleParameters& p) {
  p.airDensity = r.nonNegativeNumber("air_density_kg_m3", p.airDensity);
  p.dragCoefficient = r.nonNegativeNumber("drag_coefficient", p.dragCoefficient);
  p.frontalArea = r.nonNegativeNumber("frontal_area_m2", p.frontalArea);
  p.gravity = r.number("gravity_m_s2", p.gravity);
  p.steeringRatio = r.positiveNumber("steering_ratio", p.steeringRatio);
  p.ackermann = r.nonNegativeNumber("ackermann", p.ackermann);
  if (p.ackermann > kMaxAckermann)
    throw InputError(r.locationOf("ackermann") + ": expected 0 (parallel) to " + text(kMaxAckermann) +
                     " (1: full Ackermann), got " + text(p.ackermann));
  p.driveTorqueBias = r.number("drive_torque_bias_Nm", p.driveTorqueBias);
  if (r.has("maneuver"))
    p.maneuver = TimeSeriesSource::fromJson(r.value("maneuver"), r.locationOf("maneuver"), Maneuver::inputColumns(),
                                            Maneuver::optionalInputs());
  p.baseDirectory = r.string("base_directory", p.baseDirectory);
  if (r.has("terrain")) p.terrain = objectValue(r, "terrain");
  p.initialSpeed = r.number("initial_speed_m_s", p.initialSpeed);
  p.initialPosition = fixedArray(r, "initial_position_m", p.initialPosition);
  p.initialYaw = r.number("initial_yaw_rad", p.initialYaw);
}

}  // namespace

VehicleParameters VehicleParameters::fromJson(const nlohmann::json& j, const std::string& location) {
  JsonReader r(j, location);
  r.declare(kVehicleParameters);
  VehicleParameters p;
  readBody(r, p);
  readWheelsAndSuspension(r, p);
  readTyres(r, p);
  readBrakesAndDrive(r, p);
  readSurroundingsAndStart(r, p);
  r.finish();
  return p;
}

nlohmann::json VehicleParameters::toJson() const {
  nlohmann::json j = {
      {"chassis_mass_kg", chassisMass},
      {"chassis_inertia_kg_m2", chassisInertia},
      {"chassis_inertia_products_kg_m2", chassisProducts},
      {"wheelbase_m", wheelbase},
      {"cg_to_front_axle_m", cgToFrontAxle},
      {"track_m", track},
      {"cg_height_m", cgHeight},
      {"wheel_mass_kg", wheelMass},
      {"wheel_spin_inertia_kg_m2", wheelSpinInertia},
      {"wheel_transverse_inertia_kg_m2", wheelTransverseInertia},
      {"suspension_stiffness_N_m", suspensionStiffness},
      {"suspension_damping_N_s_m", suspensionDamping},
      {"tyre_radial_stiffness_N_m", tyreRadialStiffness},
      {"tyre_radial_damping_N_s_m", tyreRadialDamping},
      {"tyre", tyre},
      {"slip_low_speed_m_s", slipLowSpeed},
      {"rolling_resistance_coefficient", rollingResistance},
      {"brake_pad_friction", brakePadFriction},
      {"brake_piston_area_m2", brakePistonArea},
      {"brake_disc_radius_m", brakeDiscRadius},
      {"brake_front_share", brakeFrontShare},
      {"drive_front_share", driveFrontShare},
      {"feedforward_slip_limit", feedforwardSlipLimit},
      {"wheel_speed_regularization_rad_s", wheelSpeedRegularization},
      {"air_density_kg_m3", airDensity},
      {"drag_coefficient", dragCoefficient},
      {"frontal_area_m2", frontalArea},
      {"gravity_m_s2", gravity},
      {"steering_ratio", steeringRatio},
      {"ackermann", ackermann},
      {"drive_torque_bias_Nm", driveTorqueBias},
      {"terrain", terrain},
      {"initial_speed_m_s", initialSpeed},
      {"initial_position_m", initialPosition},
      {"initial_yaw_rad", initialYaw},
  };
  // One number where both axles agree, as most cars are written.
  if (wheelRadius[0] == wheelRadius[1]) j["wheel_radius_m"] = wheelRadius[0];
  else j["wheel_radius_m"] = wheelRadius;
  if (tyreRear.is_object()) j["tyre_rear"] = tyreRear;
  if (preloadGiven) j["suspension_preload_N"] = suspensionPreload;
  if (!maneuver.file.empty()) j["maneuver"] = maneuver.toJson();
  if (!baseDirectory.empty()) j["base_directory"] = baseDirectory;
  return j;
}

}  // namespace mbobs::vehicle

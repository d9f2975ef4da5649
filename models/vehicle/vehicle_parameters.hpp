#pragma once
/// The physical and numerical parameters of the 14-DOF vehicle (vehicle_model.hpp), read
/// strictly from JSON with the SI unit in every key. Defaults: the buggy-class prototype of
/// docs/vehicle.md, the same values as
/// configs/vehicles/buggy.json.
///
/// Keys (default; "per axle" keys take one number or [front, rear]):
///   chassis_mass_kg (450), chassis_inertia_kg_m2 ([Ixx, Iyy, Izz] about the centre of mass in
///   body axes, [120, 350, 400]; they must satisfy the triangle inequalities of a real body),
///   chassis_inertia_products_kg_m2 ([∫xy dm, ∫xz dm, ∫yz dm], [0, 0, 0]; the tensor's
///   off-diagonal entries are their negatives), wheelbase_m (2.0), cg_to_front_axle_m (1.15),
///   track_m (per axle, 1.3), cg_height_m (0.45: static height of the centre of mass above flat
///   ground), wheel_radius_m (per axle, 0.28, unloaded), wheel_mass_kg (15, knuckle and hub lumped in),
///   wheel_spin_inertia_kg_m2 (0.5), wheel_transverse_inertia_kg_m2 (0.3),
///   suspension_stiffness_N_m (per axle, 25000), suspension_damping_N_s_m (per axle, 2500),
///   suspension_preload_N (per axle; absent: the static corner load of the chassis, so that the
///   static travel is 0, mid-range), tyre_radial_stiffness_N_m (150000),
///   tyre_radial_damping_N_s_m (200), tyre (object: the tyre model, see makeVehicleTyre),
///   tyre_rear (object: the rear axle's tyre model; absent: the same as "tyre"),
///   slip_low_speed_m_s (0.5: v_low of the slip regularization), rolling_resistance_coefficient
///   (0.015), brake_pad_friction (0.4), brake_piston_area_m2 (7e-4), brake_disc_radius_m (0.1),
///   brake_front_share (0.6), drive_front_share (0: the share of the front wheels in the drive
///   torque of a longitudinal feed-forward, vehicle_model.hpp), feedforward_slip_limit (0: the slip
///   beyond which that feed-forward's torque fades out, vehicle_model.hpp), wheel_speed_regularization_rad_s (0.5: ω_ε of the tanh in brakes and
///   rolling resistance), air_density_kg_m3 (1.2), drag_coefficient (0.8), frontal_area_m2 (1.2),
///   gravity_m_s2 (−9.81, along z), steering_ratio (1: the maneuver's steering column divided by
///   this is the road-wheel angle), ackermann (0: parallel steer; 1: full Ackermann; above 1, up to
///   kMaxAckermann, the inner wheel steers more than full Ackermann, as "Ackermann percentage" over 100 %),
///   drive_torque_bias_Nm (0: added to the maneuver's drive torque; the "true" vehicle of an
///   experiment sets it to model a torque-sensor bias), maneuver (CSV file, or the object form of
///   time_series.hpp mapping the inputs to a log's columns (maneuver.hpp); absent: no inputs),
///   base_directory (folder that relative file names are resolved against; absent: the current
///   folder), terrain (object for makeTerrain; absent: {"type": "plane", "height_m": 0}),
///   initial_speed_m_s (5), initial_position_m ([x, y] of the centre of mass, [0, 0]),
///   initial_yaw_rad (0).
#include <array>
#include <string>

#include <nlohmann/json.hpp>

#include "mbobs/time_series.hpp"

namespace mbobs::vehicle {

/// The largest Ackermann factor accepted (1 = full Ackermann): it catches a percentage given as such
/// (100 for full), and measured steering geometries stay well below it.
inline constexpr double kMaxAckermann = 10.0;

struct VehicleParameters {
  double chassisMass = 450.0;                                   ///< kg
  std::array<double, 3> chassisInertia{120.0, 350.0, 400.0};    ///< Ixx, Iyy, Izz, kg·m²
  std::array<double, 3> chassisProducts{0.0, 0.0, 0.0};         ///< ∫xy, ∫xz, ∫yz dm, kg·m²
  double wheelbase = 2.0;                                       ///< L, m
  double cgToFrontAxle = 1.15;                                  ///< a, m (b = L − a)
  std::array<double, 2> track{1.3, 1.3};                        ///< front, rear, m
  double cgHeight = 0.45;                                       ///< m
  std::array<double, 2> wheelRadius{0.28, 0.28};                ///< R, unloaded, front, rear, m
  double wheelMass = 15.0;                                      ///< kg
  double wheelSpinInertia = 0.5;                                ///< I_s, kg·m²
  double wheelTransverseInertia = 0.3;                          ///< I_t, kg·m²
  std::array<double, 2> suspensionStiffness{25000.0, 25000.0};  ///< N/m
  std::array<double, 2> suspensionDamping{2500.0, 2500.0};      ///< N·s/m
  bool preloadGiven = false;
  std::array<double, 2> suspensionPreload{0.0, 0.0};            ///< N (if preloadGiven)
  double tyreRadialStiffness = 150000.0;                        ///< N/m
  double tyreRadialDamping = 200.0;                             ///< N·s/m
  nlohmann::json tyre = {{"type", "magic_formula"}};            ///< tyre model spec (front; rear too)
  nlohmann::json tyreRear;                                      ///< rear tyre spec; null: `tyre`
  double slipLowSpeed = 0.5;                                    ///< m/s
  double rollingResistance = 0.015;                             ///< f_r
  double brakePadFriction = 0.4;                                ///< μ_pad
  double brakePistonArea = 7e-4;                                ///< m²
  double brakeDiscRadius = 0.1;                                 ///< m
  double brakeFrontShare = 0.6;                                 ///< of the total brake torque
  double driveFrontShare = 0.0;  ///< of a longitudinal feed-forward's drive torque (0: rear drive)
  double feedforwardSlipLimit = 0.0;  ///< κ_l at which the feed-forward's torque starts to fade (0: never)
  double wheelSpeedRegularization = 0.5;                        ///< ω_ε, rad/s
  double airDensity = 1.2;                                      ///< kg/m³
  double dragCoefficient = 0.8;
  double frontalArea = 1.2;                                     ///< m²
  double gravity = -9.81;                                       ///< m/s², along z
  double steeringRatio = 1.0;
  double ackermann = 0.0;
  double driveTorqueBias = 0.0;                                 ///< N·m
  TimeSeriesSource maneuver;                                    ///< file "" = no inputs
  std::string baseDirectory;                                    ///< "" = current folder
  nlohmann::json terrain = {{"type", "plane"}, {"height_m", 0.0}};
  double initialSpeed = 5.0;                                    ///< m/s
  std::array<double, 2> initialPosition{0.0, 0.0};              ///< m
  double initialYaw = 0.0;                                      ///< rad

  double cgToRearAxle() const { return wheelbase - cgToFrontAxle; }
  /// The unloaded radius of the wheels of an axle (0 front, 1 rear), m.
  double radius(int axle) const { return wheelRadius[static_cast<std::size_t>(axle)]; }

  /// Reads the keys listed above; omitted keys keep their defaults; unknown keys, wrong types,
  /// wrong array sizes and non-physical values throw InputError naming the key.
  static VehicleParameters fromJson(const nlohmann::json& j, const std::string& location = "vehicle parameters");
  nlohmann::json toJson() const;
};

}  // namespace mbobs::vehicle

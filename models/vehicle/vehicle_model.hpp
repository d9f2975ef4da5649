#pragma once
/// The 14-DOF multibody car (docs/vehicle.md): a chassis, four wheels on guided
/// suspensions, steered front knuckles, tyres on a terrain, driven by measured inputs (steering,
/// drive torque, brake pressure). Natural coordinates plus relative coordinates where forces act
/// (García de Jalón & Bayo 1994; the vehicle observer paper of Sanjurjo Maroño, Sinigaglia and Naya
/// Villaverde, docs/vehicle.md, §3: wheel vectors fixed to the knuckle, the wheel's spin carried by
/// a relative angle, hence a q-dependent mass matrix and explicit velocity-dependent inertia
/// forces).
///
/// Frames and units: ISO 8855, global x forward at the start, y left, z up; SI; angles in rad.
/// Corners k = fl, fr, rl, rr (index 0..3).
///
/// Coordinates q (n = 47), in this order:
///   0–2    r0 = (x, y, z)             chassis centre of mass ("x", "y", "z")
///   3–5    ψ, θ, φ                    yaw, pitch, roll, Z-Y-X Tait–Bryan ("yaw", "pitch", "roll")
///   6–14   u, v, w                    chassis unit vectors: body x forward, y left, z up
///                                     ("u_x", "u_y", "u_z", "v_x", ..., "w_z")
///   15–26  c_k (3 each)               wheel centres ("c_fl_x", ..., "c_rr_z")
///   27–38  a_k (3 each)               wheel axes, unit, fixed to the knuckle, pointing LEFT on
///                                     every wheel ("a_fl_x", ..., "a_rr_z")
///   39–42  s_k                        suspension travel, m, positive = EXTENSION (the wheel moves
///                                     away from the chassis, along e = −w) ("suspension_fl", ...)
///   43–46  θ_k                        wheel angle relative to the knuckle about a_k, positive =
///                                     rolling forward ("wheel_angle_fl", ...)
/// Independent coordinates (f = 14): x, y, z, ψ, θ, φ, s_fl..s_rr, θ_fl..θ_rr.
///
/// Constraints Φ (m = 33), in this order:
///   0–8    [u v w] − R_z(ψ) R_y(θ) R_x(φ) = 0, column by column (u: rows 0–2, v: 3–5, w: 6–8).
///          They replace the six orthonormality constraints of natural coordinates and make the
///          angles valid independent coordinates through any yaw (singular only at θ = ±π/2).
///   9–20   c_k − r0 − [u v w](h_k + s_k e) = 0 (3 per corner): h_k the body-frame wheel centre at
///          zero travel, e = (0, 0, −1) the travel direction. s_k is relative, so the spring and
///          damper act on it alone and their reaction on the chassis comes through Φ.
///   21–32  per corner, 3 rows: rear a_k − v = 0; front a_k·w = 0, ½(a_k·a_k − 1) = 0 and the
///          steering (driving, rheonomic) constraint a_k·u = −sin δ_k(t), Φ(q) = b(t) with b in that
///          row only (drivingTerms), δ_k the road-wheel angle of the wheel (positive = steering
///          left) from the maneuver's steering input, with an optional Ackermann correction.
/// The knuckle frame (a_k, w, n_k = a_k × w) is orthonormal on the manifold (the steering axis is
/// the chassis z axis; rear knuckles are the chassis'), so the knuckle's angular velocity about
/// the wheel axis is ω_k·a_k = ẇ·n_k.
///
/// Mass matrix (hasConstantMassMatrix() false):
///   chassis   ½ m ṙ0² + ½ Σ_ij J_ij ẋ_i·ẋ_j over (x_1, x_2, x_3) = (u, v, w), with J = ½ tr(I) 1 − I
///             the second moments ∫ x̄_i x̄_j dm about the centre of mass (I the inertia tensor in
///             body axes): the constant block [m 1₃, 0; 0, J ⊗ 1₃]; no inertia on the angles;
///   wheel k   ½ m_w ċ_k² + ½ I_t ȧ_k² + ½ I_s σ_k², spin rate σ_k = θ̇_k + ẇ·(a_k × w)
///             (|ȧ_k| is the wheel's angular speed about axes normal to a_k), so
///             M_k = m_w 1 on c_k, I_t 1 on a_k, and I_s B_k B_kᵀ with B_k = ∂σ_k/∂q̇
///             (1 on θ_k, a_k × w on w): this last term depends on q.
/// Velocity-dependent inertia forces, Q_v = ½ ∂(q̇ᵀMq̇)/∂q − Ṁ q̇ (Lagrange's equations with M(q)),
/// derived from the spin term, with β_k = ẇ·(ȧ_k × w):
///   on a_k:  I_s σ_k (w × ẇ)
///   on w:    I_s σ_k (2 ẇ × a_k − ȧ_k × w) − I_s β_k (a_k × w)     (summed over the corners)
///   on θ_k:  −I_s β_k
/// They are added to forces() (the gyroscopic moments of the spinning wheels included).
///
/// Forces (parameters in vehicle_parameters.hpp):
///   gravity       m g on r0 and m_w g on every c_k (g along z);
///   suspension    on s_k: F0_k − k s_k − c ṡ_k, F0 the preload (default: static corner load of the
///                 chassis, so the static travel is 0);
///   tyre, normal  radial deflection δ_k = R |n⊥| − n·(c_k − p_ground) of the wheel circle (radius
///                 R, axis a_k) against the terrain plane at the wheel (height and normal from the
///                 terrain at c_k's x, y; n⊥ = n − (n·a)a), Fz = k_t δ + c_t δ̇ when δ > 0 and that
///                 is > 0, else 0; applied as Q = −Fz ∂δ/∂q (the potential ½ k_t δ² and its
///                 damper: the force at the lowest point of the undeformed circle along n);
///   tyre, tangent contact point P at ρ = (R − δ) d̂ from c_k, d̂ = −n⊥/|n⊥|; the slips from
///                 tyre/contact_kinematics.hpp with v = velocity of the knuckle point at P,
///                 ω = θ̇_k (relative spin) and Re = R − δ, so that vx − ω Re and vy are the
///                 velocities of the wheel's material point at P; Fx, Fy from the TyreModel, applied
///                 at the material point, Q = J_Pᵀ (Fx x + Fy y), J_P = ∂v_P/∂q̇ (with its θ̇_k
///                 column a_k × ρ); the aligning moment Mz (if the tyre model has one) as a torque
///                 Mz n on the wheel;
///   rolling res.  on θ_k: −f_r Fz R tanh(θ̇_k/ω_ε);
///   brakes        on θ_k: −T_b tanh(θ̇_k/ω_ε), T_b = μ_pad p(t) A_piston r_disc · 2 pads, scaled by
///                 2·share on the front and 2·(1 − share) on the rear wheels;
///   drive         on θ_rl, θ_rr: (T(t) + bias)/2 each (reaction on the knuckle through θ_k);
///   feed-forward  with a measured longitudinal acceleration a_x(t) among the inputs (a log
///                 without torque or brake pressure): a torque on every θ_k asking the tyres for
///                 m_eq a_x along the car (m_eq = the whole mass + Σ I_s/r_k², r_k the static
///                 loaded radius), shared drive_front_share : 1 − drive_front_share between the
///                 axles for a_x ≥ 0 and brake_front_share : 1 − brake_front_share for a_x < 0;
///                 with feedforward_slip_limit κ_l > 0, a wheel keeps all its torque up to a slip
///                 κ_l in the torque's direction and none beyond 2 κ_l (smoothstep between, in K
///                 and C too), as ABS and traction control keep a wheel from locking or spinning;
///   drag          on r0: −½ ρ C_d A |ṙ0| ṙ0.
///
/// Force Jacobians K = −∂Q/∂q, C = −∂Q/∂q̇ (forceJacobians): exact, including the inertia forces
/// and the tyres (the corner forces are evaluated on dual numbers, vehicle_dual.hpp, chaining the
/// TyreForces and ContactSlip derivatives), with two documented exceptions: the terrain's normal
/// is taken as locally constant (exact on a plane and inside a mesh triangle), and the aligning
/// moment Mz enters with its value only (TyreForces has no Mz derivatives; the Magic Formula of
/// tyre/ has Mz = 0). These K and C are not symmetric (tyres, gyroscopic terms);
/// forceJacobianValues gives the same exact values on the sparse pattern. The sparse ALI3-P takes
/// their SYMMETRIC PARTS, ½(K + Kᵀ) and ½(C + Cᵀ) (its tangent is a Cholesky factorization that
/// reads one triangle, and its mass-orthogonal projections must use the same W as its tangent),
/// so the sparse path's Newton iteration is a quasi-Newton one (tests/vehicle: it still converges
/// in a few iterations); the dense path uses the exact matrices.
///
/// Inputs: a maneuver CSV (maneuver.hpp) named by the parameter "maneuver" (a recorded log with
/// the input columns will do), reported by inputNames()/inputs() for record-log. Outputs (outputNames):
/// speed, yaw rate, sideslip, accelerations, per-corner travel, loads, wheel speeds, slips and
/// forces, steering angles. Bodies for sensors: "chassis" (r0, u, v, w).
///
/// Model errors (withErrors): gravity (g + 1·scale m/s²), initial_position (x and y + 1 m·scale,
/// yaw + 0.05 rad·scale), initial_velocity (speed + 1 m/s·scale), mass (chassis ×(1 + scale/10)),
/// damping_removed (suspension dampers ×(1 − scale)), damping_added (+250 N·s/m·scale on every
/// damper); bar_length and constant_torque have no meaning here and throw InputError.
///
/// Immutable and thread-safe; no evaluation allocates.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "maneuver.hpp"
#include "mbobs/model.hpp"
#include "terrain/terrain.hpp"
#include "tyre/contact_kinematics.hpp"
#include "tyre/tyre_model.hpp"
#include "vehicle_parameters.hpp"

namespace mbobs::vehicle {

/// Index layout of q and of Φ.
namespace layout {
constexpr int n = 47, m = 33, f = 14;
constexpr int r0 = 0, yaw = 3, pitch = 4, roll = 5, u = 6, v = 9, w = 12;
constexpr int centre(int k) { return 15 + 3 * k; }
constexpr int axis(int k) { return 27 + 3 * k; }
constexpr int travel(int k) { return 39 + k; }
constexpr int wheelAngle(int k) { return 43 + k; }
constexpr int cornerRow(int k) { return 9 + 3 * k; }
constexpr int axleRow(int k) { return 21 + 3 * k; }
constexpr int steeringRow(int k) { return 21 + 3 * k + 2; }  ///< front corners only
constexpr bool isFront(int k) { return k < 2; }
constexpr bool isLeft(int k) { return k % 2 == 0; }
}  // namespace layout

/// What one corner's tyre is doing (for outputs and tests).
struct CornerState {
  double deflection_m = 0.0;         ///< δ (negative: off the ground)
  double load_N = 0.0;               ///< Fz
  double longitudinalSlip = 0.0;     ///< κ
  double slipAngle_rad = 0.0;        ///< α
  double camber_rad = 0.0;           ///< γ
  double longitudinalForce_N = 0.0;  ///< Fx (contact frame)
  double lateralForce_N = 0.0;       ///< Fy
  double wheelSpeed_rad_s = 0.0;     ///< θ̇ + ω_knuckle·a
  Eigen::Vector3d contactPoint = Eigen::Vector3d::Zero();
};

class VehicleModel final : public Model {
public:
  static constexpr const char* kCornerNames[4] = {"fl", "fr", "rl", "rr"};

  /// Reads the maneuver and builds the terrain and tyre of the parameters (InputError naming
  /// the key or file:line).
  explicit VehicleModel(VehicleParameters parameters = VehicleParameters());

  std::string name() const override { return "vehicle"; }
  int coordinateCount() const override { return layout::n; }
  int constraintCount() const override { return layout::m; }
  const std::vector<int>& independentIndices() const override { return independent_; }
  std::vector<std::string> coordinateNames() const override;
  /// The static pose at the start: x, y, yaw from the parameters, wheel angles 0, the front wheels
  /// steered as the maneuver says at t = 0, and z, pitch, roll and the travels in static
  /// equilibrium on the terrain (geometricPose() refined by Newton on the generalized forces).
  /// A consistent q: the position problem has nothing left to do.
  Eigen::VectorXd initialPositionGuess() const override;
  /// The first approximation of the static pose: every tyre at its static deflection on the
  /// ground below it, the chassis fitted to the four wheel-centre heights, the travels taking up
  /// the rest (exact but for the pitch's second-order shift of the load split on flat ground).
  Eigen::VectorXd geometricPose() const;
  /// Forward speed "initial_speed_m_s" along the heading (following the terrain's slope), no
  /// rotation, no travel rate, wheel spins rolling without slip at the static loaded radius.
  Eigen::VectorXd initialIndependentVelocity() const override;

  bool hasConstantMassMatrix() const override { return false; }
  void massMatrix(ConstVectorRef q, MatrixRef M) const override;
  void constraints(ConstVectorRef q, VectorRef phi) const override;
  void constraintJacobian(ConstVectorRef q, MatrixRef phiq) const override;
  void constraintJacobianDot(ConstVectorRef q, ConstVectorRef v, MatrixRef out) const override;
  void constraintJacobianDotTimesVelocity(ConstVectorRef q, ConstVectorRef qp, VectorRef out) const override;
  void velocityTermJacobian(ConstVectorRef q, ConstVectorRef qp, MatrixRef out) const override;
  bool hasDrivingConstraints() const override { return true; }
  void drivingTerms(double t, VectorRef b, VectorRef bDot, VectorRef bDdot) const override;

  void forces(ConstVectorRef q, ConstVectorRef qp, double t, VectorRef Q) const override;
  void forceJacobians(ConstVectorRef q, ConstVectorRef qp, double t, MatrixRef K, MatrixRef C) const override;
  /// Gravity, suspension springs (with preload) and tyre radial springs.
  double potentialEnergy(ConstVectorRef q) const override;

  std::vector<SpatialBody> spatialBodies() const override;
  std::vector<std::string> outputNames() const override;
  void outputs(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, double t, VectorRef values) const override;
  nlohmann::json parameters() const override { return parameters_.toJson(); }
  std::unique_ptr<Model> withErrors(const ModelErrors& errors) const override;

  /// Maneuver::inputColumns(): steering_rad, drive_torque_Nm, brake_pressure_Pa.
  std::vector<std::string> inputNames() const override;
  /// The maneuver at t (steering column as given, drive torque without drive_torque_bias_Nm).
  void inputs(double t, VectorRef values) const override;

  bool hasSparseStructure() const override { return true; }
  SparsityPattern constraintJacobianPattern() const override { return jacobianPattern_; }
  SparsityPattern massMatrixPattern() const override { return massPattern_; }
  SparsityPattern forceJacobianPattern() const override { return forcePattern_; }
  void constraintJacobianValues(ConstVectorRef q, VectorRef values) const override;
  void constraintJacobianDotValues(ConstVectorRef q, ConstVectorRef v, VectorRef values) const override;
  void massMatrixValues(ConstVectorRef q, VectorRef values) const override;
  /// K and C exactly as forceJacobians (not symmetrized; see above).
  void forceJacobianValues(ConstVectorRef q, ConstVectorRef qp, double t, VectorRef kValues,
                           VectorRef cValues) const override;

  // --- Vehicle-specific queries -------------------------------------------------------------
  const VehicleParameters& vehicleParameters() const { return parameters_; }
  const Maneuver& maneuver() const { return *maneuver_; }
  const Terrain& terrain() const { return *terrain_; }
  /// The tyre model of an axle (0 front, 1 rear).
  const TyreModel& tyre(int axle = 0) const { return *tyres_[static_cast<std::size_t>(axle)]; }
  /// Body-frame wheel centre at zero travel, m.
  const Eigen::Vector3d& hardpoint(int k) const { return hardpoints_[static_cast<std::size_t>(k)]; }
  /// Static tyre load (N) and radial deflection (m) of corner k on flat ground.
  double staticLoad(int k) const { return staticLoad_[static_cast<std::size_t>(k)]; }
  double staticDeflection(int k) const { return staticLoad(k) / parameters_.tyreRadialStiffness; }
  /// The road-wheel steering angle of corner k (0 at the rear) at time t, and its first two
  /// time derivatives.
  void steeringAngle(int k, double t, double& angle, double& rate, double& acceleration) const;
  /// The tyre of corner k at (q, q̇).
  CornerState cornerState(int k, ConstVectorRef q, ConstVectorRef qp) const;
  /// Total mass (chassis + wheels), kg.
  double totalMass() const { return parameters_.chassisMass + 4.0 * parameters_.wheelMass; }

private:
  VehicleModel(VehicleParameters parameters, std::shared_ptr<const Maneuver> maneuver,
               std::shared_ptr<const Terrain> terrain, std::array<std::shared_ptr<const TyreModel>, 2> tyres);
  void build();
  /// feedforwardTorque_ from the parameters and the static loads (build()).
  void setFeedforward();

  template <class Emit>
  void forEachJacobianEntry(ConstVectorRef q, const double* v, Emit&& emit) const;
  template <class Add>
  void addMass(ConstVectorRef q, Add&& add) const;
  template <class AddK, class AddC>
  void addForceJacobians(ConstVectorRef q, ConstVectorRef qp, double t, AddK&& addK, AddC&& addC) const;
  /// N·m on wheel k at the maneuver's inputs `in`: the drive torque (rear wheels), the brakes'
  /// torque before its tanh of the spin, and the a_x feed-forward's torque.
  struct WheelTorques {
    double drive = 0.0, brake = 0.0, feedforward = 0.0;
  };
  WheelTorques wheelTorques(int k, const ManeuverInputs& in) const;

  VehicleParameters parameters_;
  std::shared_ptr<const Maneuver> maneuver_;
  std::shared_ptr<const Terrain> terrain_;
  std::array<std::shared_ptr<const TyreModel>, 2> tyres_;  ///< front, rear
  std::shared_ptr<const ContactKinematics> contact_;
  std::vector<int> independent_;
  std::array<Eigen::Vector3d, 4> hardpoints_;
  std::array<double, 4> staticLoad_{}, preload_{}, springRate_{}, damperRate_{}, brakeScale_{};
  /// N·m per m/s² of the measured longitudinal acceleration, per corner: [driving, braking].
  std::array<std::array<double, 2>, 4> feedforwardTorque_{};
  Eigen::Matrix3d secondMoments_;  ///< J
  SparsityPattern jacobianPattern_, massPattern_, forcePattern_;
  std::vector<int> massSlot_, forceSlot_;  ///< n×n (row-major) → pattern entry, −1 if none
};

}  // namespace mbobs::vehicle

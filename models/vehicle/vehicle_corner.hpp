#pragma once
/// The generalized forces of one corner of the vehicle (vehicle_model.hpp): the wheel's
/// velocity-dependent inertia forces, brake, drive and rolling-resistance torques, and the tyre
/// (radial spring and damper, contact slips, tyre model forces at the contact point). Written
/// once for T = double (forces()) and T = Dual<19> (forceJacobians(): exact ∂Q/∂q and ∂Q/∂q̇ of
/// the corner). Internal to the vehicle model.
///
/// Local inputs, in the order of the dual variables: c (0–2), a (3–5), w (6–8), ċ (9–11),
/// ȧ (12–14), ẇ (15–17), θ̇ (18). Outputs: the generalized forces on c, a, w and θ.
#include <Eigen/Core>

#include "terrain/terrain.hpp"
#include "tyre/tyre_model.hpp"
#include "vehicle_dual.hpp"
#include "tyre/contact_kinematics.hpp"

namespace mbobs::vehicle::detail {

constexpr int kCornerInputs = 19;
using CornerDual = Dual<kCornerInputs>;

struct CornerConstants {
  double radius = 0.0;            ///< R, m
  double radialStiffness = 0.0;   ///< k_t, N/m
  double radialDamping = 0.0;     ///< c_t, N·s/m
  double rollingResistance = 0.0; ///< f_r
  double wheelSpeedScale = 1.0;   ///< ω_ε, rad/s
  double spinInertia = 0.0;       ///< I_s, kg·m²
  double feedforwardSlipLimit = 0.0;  ///< κ_l of feedforwardShare (0: no limit)
  const Terrain* terrain = nullptr;
  const TyreModel* tyre = nullptr;
  const ContactKinematics* contact = nullptr;
};

template <class T>
struct CornerForces {
  V3<T> onCentre, onAxis, onZ;  ///< Q on c, a, w
  T onAngle{};                  ///< Q on θ
};

/// What the corner's tyre is doing, for outputs (double evaluation only).
struct CornerDiagnostics {
  double deflection = 0.0, load = 0.0, slip = 0.0, angle = 0.0, camber = 0.0, fx = 0.0, fy = 0.0, spin = 0.0;
  Eigen::Vector3d contactPoint = Eigen::Vector3d::Zero();
};

template <class T>
inline T rowDot(const Eigen::RowVector3d& r, const V3<T>& v) {
  return r(0) * v.x + r(1) * v.y + r(2) * v.z;
}
template <class T>
inline V3<T> matVec(const Eigen::Matrix3d& m, const V3<T>& v) {
  return {m(0, 0) * v.x + m(0, 1) * v.y + m(0, 2) * v.z, m(1, 0) * v.x + m(1, 1) * v.y + m(1, 2) * v.z,
          m(2, 0) * v.x + m(2, 1) * v.y + m(2, 2) * v.z};
}
template <class T>
inline V3<T> variationOf(const V3<T>& v) {
  return {variation(v.x), variation(v.y), variation(v.z)};
}
inline Eigen::Vector3d valueOf(const V3<double>& v) { return {v.x, v.y, v.z}; }
template <int N>
inline Eigen::Vector3d valueOf(const V3<Dual<N>>& v) {
  return {v.x.v, v.y.v, v.z.v};
}
template <class T>
inline V3<T> constant(const Eigen::Vector3d& v) {
  return {T(v.x()), T(v.y()), T(v.z())};
}

/// The share of a feed-forward torque the wheel keeps at longitudinal slip κ: 1 until the slip
/// in the torque's direction reaches κ_l, fading (smoothstep, C¹) to 0 at 2 κ_l, as a driver's
/// ABS and traction control keep a wheel from locking or spinning up. Without it, a torque that
/// asks for more than the tyre can give in combined slip runs the wheel away.
template <class T>
T feedforwardShare(const T& kappa, double torque, double limit) {
  if (!(limit > 0.0) || torque == 0.0) return T(1.0);
  const T s = ((torque > 0.0 ? 1.0 : -1.0) / limit) * kappa - 1.0;
  if (!(value(s) > 0.0)) return T(1.0);
  if (value(s) >= 1.0) return T(0.0);
  return 1.0 - (s * s) * (3.0 - 2.0 * s);
}

/// The radial deflection δ of the wheel circle (centre c, axis a, radius R) against the terrain
/// plane at the wheel, with the ground normal and the pieces the forces reuse.
template <class T>
struct Deflection {
  T delta{};          ///< δ, m (negative: off the ground)
  V3<T> normal;       ///< n (constant)
  V3<T> inPlane;      ///< n⊥ = n − (n·a) a
  T inPlaneLength{};  ///< |n⊥|
  T normalOnAxis{};   ///< n·a
};

template <class T>
Deflection<T> deflection(const CornerConstants& k, const V3<T>& c, const V3<T>& a) {
  double h0 = 0.0;
  Eigen::Vector3d ng;
  k.terrain->query(value(c.x), value(c.y), h0, ng);
  // Height of the local ground plane below c, with its slope (−n_x/n_z, −n_y/n_z).
  const T h = h0 + (-ng.x() / ng.z()) * variation(c.x) + (-ng.y() / ng.z()) * variation(c.y);
  Deflection<T> out;
  out.normal = constant<T>(ng);
  out.normalOnAxis = dot(out.normal, a);
  out.inPlane = out.normal - out.normalOnAxis * a;
  out.inPlaneLength = sqrt(dot(out.inPlane, out.inPlane));
  out.delta = k.radius * out.inPlaneLength - ng.z() * (c.z - h);
  return out;
}

template <class T>
CornerForces<T> cornerForces(const CornerConstants& k, const V3<T>& c, const V3<T>& a, const V3<T>& w,
                             const V3<T>& cd, const V3<T>& ad, const V3<T>& wd, const T& thd,
                             double driveTorque, double brakeTorque, double feedforwardTorque,
                             CornerDiagnostics* diagnostics) {
  CornerForces<T> out;
  const double Is = k.spinInertia;
  // Spin inertia: σ = θ̇ + ẇ·(a × w), β = ẇ·(ȧ × w) (vehicle_model.hpp).
  const V3<T> n = cross(a, w);
  const T sigma = thd + dot(wd, n);
  const T beta = dot(wd, cross(ad, w));
  out.onAxis = (Is * sigma) * cross(w, wd);
  out.onZ = (Is * sigma) * (2.0 * cross(wd, a) - cross(ad, w)) - (Is * beta) * n;
  out.onAngle = -Is * beta;
  // Drive and brake torques between knuckle and wheel.
  const T spinSign = tanh(thd / k.wheelSpeedScale);
  out.onAngle = out.onAngle + (driveTorque + feedforwardTorque) - brakeTorque * spinSign;
  if (diagnostics) diagnostics->spin = value(sigma);

  // Radial spring and damper: Q = −Fz ∂δ/∂q.
  const Deflection<T> g = deflection(k, c, a);
  if (diagnostics) diagnostics->deflection = value(g.delta);
  if (!(value(g.delta) > 0.0)) return out;
  const double R = k.radius;
  const V3<T> dDelta_dAxis = (-R / g.inPlaneLength) * (dot(g.inPlane, a) * g.normal + g.normalOnAxis * g.inPlane);
  const T deltaDot = -dot(g.normal, cd) + dot(dDelta_dAxis, ad);
  const T Fz = k.radialStiffness * g.delta + k.radialDamping * deltaDot;
  if (!(value(Fz) > 0.0)) return out;
  out.onCentre = Fz * g.normal;
  out.onAxis = out.onAxis - Fz * dDelta_dAxis;

  // Contact point P: the wheel's material point at ρ = (R − δ) d̂ from the centre.
  const V3<T> down = (-1.0 / g.inPlaneLength) * g.inPlane;
  const T loadedRadius = R - g.delta;
  const V3<T> rho = loadedRadius * down;
  const T rhoZ = dot(rho, w), rhoN = dot(rho, n);
  const V3<T> nDot = cross(ad, w) + cross(a, wd);
  const V3<T> carrier = cd + rhoZ * wd + rhoN * nDot;  // knuckle point at P
  WheelMotion motion;
  motion.velocity = valueOf(carrier);
  motion.spinRate_rad_s = value(thd);
  motion.rollingRadius_m = value(loadedRadius);
  motion.axis = valueOf(a);
  motion.normal = valueOf(g.normal);
  const ContactSlip slip = k.contact->evaluate(motion);
  const TyreForces tf = k.tyre->forces(slip.tyreSlip(value(Fz)));
  T Fx = tf.longitudinal_N, Fy = tf.lateral_N;
  T kappa = slip.longitudinalSlip;
  V3<T> x = constant<T>(slip.heading), y = constant<T>(slip.lateral);
  if constexpr (IsDual<T>::value) {
    const V3<T> dv = variationOf(carrier), da = variationOf(a);
    const T dKappa = rowDot(slip.dSlip_dVelocity, dv) + slip.dSlip_dSpin * variation(thd) +
                     slip.dSlip_dRadius * variation(loadedRadius) + rowDot(slip.dSlip_dAxis, da);
    const T dAlpha = rowDot(slip.dAngle_dVelocity, dv) + rowDot(slip.dAngle_dAxis, da);
    const T dGamma = rowDot(slip.dCamber_dAxis, da);
    const T dFz = variation(Fz);
    kappa = kappa + dKappa;
    Fx = Fx + tf.dFx_dLoad * dFz + tf.dFx_dSlip * dKappa + tf.dFx_dAngle * dAlpha + tf.dFx_dCamber * dGamma;
    Fy = Fy + tf.dFy_dLoad * dFz + tf.dFy_dSlip * dKappa + tf.dFy_dAngle * dAlpha + tf.dFy_dCamber * dGamma;
    x = x + matVec(slip.dHeading_dAxis, da);
    y = y + matVec(slip.dLateral_dAxis, da);
  }
  const V3<T> F = Fx * x + Fy * y;
  // Q = J_Pᵀ F with v_P = ċ + ρ_z ẇ + ρ_n (ȧ × w + a × ẇ) + θ̇ a × ρ.
  out.onCentre += F;
  out.onZ += rhoZ * F + rhoN * cross(F, a);
  out.onAxis += rhoN * cross(w, F);
  out.onAngle = out.onAngle + dot(F, cross(a, rho));
  if (tf.aligningMoment_Nm != 0.0) {
    // A torque τ on the wheel: power τ·ω_wheel, ω_wheel = (ẇ·n) a − (ȧ·n) w + (ȧ·w) n + θ̇ a.
    const V3<T> tau = tf.aligningMoment_Nm * g.normal;
    out.onZ += dot(tau, a) * n;
    out.onAxis += dot(tau, n) * w - dot(tau, w) * n;
    out.onAngle = out.onAngle + dot(tau, a);
  }
  out.onAngle = out.onAngle - (k.rollingResistance * R) * Fz * spinSign;
  if (feedforwardTorque != 0.0 && k.feedforwardSlipLimit > 0.0)
    out.onAngle = out.onAngle - feedforwardTorque * (1.0 - feedforwardShare(kappa, feedforwardTorque, k.feedforwardSlipLimit));
  if (diagnostics) {
    diagnostics->load = value(Fz);
    diagnostics->slip = slip.longitudinalSlip;
    diagnostics->angle = slip.slipAngle_rad;
    diagnostics->camber = slip.camber_rad;
    diagnostics->fx = tf.longitudinal_N;
    diagnostics->fy = tf.lateral_N;
    diagnostics->contactPoint = valueOf(c) + valueOf(rho);
  }
  return out;
}

}  // namespace mbobs::vehicle::detail

#include "vehicle_model.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <utility>

#include <Eigen/Dense>
#include <Eigen/LU>

#include "mbobs/error.hpp"
#include "mbobs/kinematics.hpp"
#include "vehicle_corner.hpp"
#include "vehicle_environment.hpp"

namespace mbobs::vehicle {

using namespace layout;

namespace {

// The elementary rotation about body axis `axis` (0 = x, 1 = y, 2 = z) by an angle with cosine c
// and sine s, differentiated p times: the 2×2 block is the rotation by angle + pπ/2, the axis
// entry is 1 for p = 0 and 0 after.
Eigen::Matrix3d elementary(int axis, double c, double s, int p) {
  double cp = c, sp = s;
  switch (p % 4) {
    case 1: cp = -s; sp = c; break;
    case 2: cp = -c; sp = -s; break;
    case 3: cp = s; sp = -c; break;
    default: break;
  }
  const int i = axis == 2 ? 0 : (axis == 1 ? 2 : 1);  // the rotated plane (i → j)
  const int j = axis == 2 ? 1 : (axis == 1 ? 0 : 2);
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  M(i, i) = cp;
  M(i, j) = -sp;
  M(j, i) = sp;
  M(j, j) = cp;
  M(axis, axis) = p == 0 ? 1.0 : 0.0;
  return M;
}

// R = R_z(ψ) R_y(θ) R_x(φ) and its partial derivatives up to third order.
struct Rotation {
  std::array<Eigen::Matrix3d, 4> Z, Y, X;
  Rotation(double psi, double theta, double phi) {
    for (int p = 0; p < 4; ++p) {
      Z[static_cast<std::size_t>(p)] = elementary(2, std::cos(psi), std::sin(psi), p);
      Y[static_cast<std::size_t>(p)] = elementary(1, std::cos(theta), std::sin(theta), p);
      X[static_cast<std::size_t>(p)] = elementary(0, std::cos(phi), std::sin(phi), p);
    }
  }
  /// ∂^(p+q+r) R / ∂ψ^p ∂θ^q ∂φ^r.
  Eigen::Matrix3d d(int p, int q, int r) const {
    return Z[static_cast<std::size_t>(p)] * Y[static_cast<std::size_t>(q)] * X[static_cast<std::size_t>(r)];
  }
  /// The derivative with respect to the listed angles (0 = ψ, 1 = θ, 2 = φ).
  Eigen::Matrix3d along(std::initializer_list<int> angles) const {
    int count[3] = {0, 0, 0};
    for (int a : angles) ++count[a];
    return d(count[0], count[1], count[2]);
  }
};

Eigen::Vector3d segment(ConstVectorRef q, int i) { return q.segment<3>(i); }
detail::V3<double> v3(ConstVectorRef q, int i) { return {q[i], q[i + 1], q[i + 2]}; }

constexpr double kTravelDirection[3] = {0.0, 0.0, -1.0};  // e, body frame

// The ten generalized coordinates a corner's forces act on (c, a, w, θ) and the nineteen local
// inputs of its dual evaluation mapped to q (positions 0–8) and q̇ (9–18).
std::array<int, 10> cornerRows(int k) {
  return {centre(k), centre(k) + 1, centre(k) + 2, axis(k), axis(k) + 1, axis(k) + 2, w, w + 1, w + 2, wheelAngle(k)};
}

}  // namespace

VehicleModel::VehicleModel(VehicleParameters parameters) : parameters_(std::move(parameters)) {
  const std::string where = "vehicle parameters";
  namespace fs = std::filesystem;
  const fs::path base = parameters_.baseDirectory.empty() ? fs::current_path() : fs::path(parameters_.baseDirectory);
  maneuver_ = parameters_.maneuver.file.empty() ? std::make_shared<Maneuver>()
                                                : std::make_shared<Maneuver>(Maneuver::fromSource(parameters_.maneuver, base));
  terrain_ = std::shared_ptr<const Terrain>(makeTerrain(parameters_.terrain, base, where + "/terrain"));
  tyres_[0] = std::shared_ptr<const TyreModel>(makeVehicleTyre(parameters_.tyre, where + "/tyre"));
  tyres_[1] = parameters_.tyreRear.is_object()
                  ? std::shared_ptr<const TyreModel>(makeVehicleTyre(parameters_.tyreRear, where + "/tyre_rear"))
                  : tyres_[0];
  build();
}

VehicleModel::VehicleModel(VehicleParameters parameters, std::shared_ptr<const Maneuver> maneuver,
                           std::shared_ptr<const Terrain> terrain, std::array<std::shared_ptr<const TyreModel>, 2> tyres)
    : parameters_(std::move(parameters)), maneuver_(std::move(maneuver)), terrain_(std::move(terrain)),
      tyres_(std::move(tyres)) {
  build();
}

void VehicleModel::build() {
  const auto& p = parameters_;
  contact_ = std::make_shared<ContactKinematics>(p.slipLowSpeed);
  independent_ = {r0, r0 + 1, r0 + 2, yaw, pitch, roll};
  for (int k = 0; k < 4; ++k) independent_.push_back(travel(k));
  for (int k = 0; k < 4; ++k) independent_.push_back(wheelAngle(k));
  setDependentIndices();

  // Geometry: wheel centres at zero travel, at the unloaded radius below a centre of mass at
  // cg_height_m (the static pose then sits lower by the tyre deflections).
  const double a = p.cgToFrontAxle, b = p.cgToRearAxle(), L = p.wheelbase;
  const double g = std::abs(p.gravity);
  for (int k = 0; k < 4; ++k) {
    const auto axle = static_cast<std::size_t>(isFront(k) ? 0 : 1);
    const auto K = static_cast<std::size_t>(k);
    hardpoints_[K] = {isFront(k) ? a : -b, (isLeft(k) ? 0.5 : -0.5) * p.track[axle], p.wheelRadius[axle] - p.cgHeight};
    const double sprung = p.chassisMass * g * (isFront(k) ? b : a) / (2.0 * L);
    preload_[K] = p.preloadGiven ? p.suspensionPreload[axle] : sprung;
    staticLoad_[K] = preload_[K] + p.wheelMass * g;
    springRate_[K] = p.suspensionStiffness[axle];
    damperRate_[K] = p.suspensionDamping[axle];
    brakeScale_[K] = 2.0 * (isFront(k) ? p.brakeFrontShare : 1.0 - p.brakeFrontShare);
  }
  setFeedforward();
  // Second moments J = ½ tr(I) 1 − I about the centre of mass, with the tensor's off-diagonal
  // entries −∫xy dm, ...: J's off-diagonal entries are the products themselves.
  const auto& I = p.chassisInertia;
  const auto& P = p.chassisProducts;
  const double half = 0.5 * (I[0] + I[1] + I[2]);
  secondMoments_ << half - I[0], P[0], P[1], P[0], half - I[1], P[2], P[1], P[2], half - I[2];
  if (secondMoments_.selfadjointView<Eigen::Lower>().eigenvalues().minCoeff() <= 0.0)
    throw InputError("vehicle parameters/chassis_inertia_products_kg_m2: the inertia tensor is not that of a "
                     "real body (its second moments are not positive definite)");

  // Sparse patterns.
  const Eigen::VectorXd q0 = geometricPose();
  jacobianPattern_ = SparsityPattern();
  jacobianPattern_.rows = m;
  jacobianPattern_.cols = n;
  forEachJacobianEntry(q0, nullptr, [&](int r, int c, double) { jacobianPattern_.add(r, c); });

  auto toPattern = [](const std::set<std::pair<int, int>>& entries, SparsityPattern& pattern, std::vector<int>& slot) {
    pattern = SparsityPattern();
    pattern.rows = pattern.cols = n;
    slot.assign(static_cast<std::size_t>(n * n), -1);
    for (const auto& [col, row] : entries) {  // column by column
      slot[static_cast<std::size_t>(row * n + col)] = static_cast<int>(pattern.size());
      pattern.add(row, col);
    }
  };
  std::set<std::pair<int, int>> mass;  // (col, row)
  addMass(q0, [&](int r, int c, double) { mass.emplace(c, r); });
  toPattern(mass, massPattern_, massSlot_);

  std::set<std::pair<int, int>> force;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) force.emplace(r0 + j, r0 + i);
  for (int k = 0; k < 4; ++k) {
    force.emplace(travel(k), travel(k));
    const auto rows = cornerRows(k);
    for (int r : rows)
      for (int c : rows) force.emplace(c, r);
  }
  toPattern(force, forcePattern_, forceSlot_);
}

std::vector<std::string> VehicleModel::coordinateNames() const {
  std::vector<std::string> names = {"x", "y", "z", "yaw", "pitch", "roll"};
  const char* xyz[3] = {"_x", "_y", "_z"};
  for (const char* vector : {"u", "v", "w"})
    for (const char* component : xyz) names.push_back(std::string(vector) + component);
  for (const char* prefix : {"c_", "a_"})
    for (const char* corner : kCornerNames)
      for (const char* component : xyz) names.push_back(std::string(prefix) + corner + component);
  for (const char* corner : kCornerNames) names.push_back(std::string("suspension_") + corner);
  for (const char* corner : kCornerNames) names.push_back(std::string("wheel_angle_") + corner);
  return names;
}

// ---- Inputs ---------------------------------------------------------------------------------

void VehicleModel::steeringAngle(int k, double t, double& angle, double& rate, double& acceleration) const {
  angle = rate = acceleration = 0.0;
  if (!isFront(k)) return;
  const ManeuverInputs in = maneuver_->at(t);
  const double delta = in.steering / parameters_.steeringRatio;
  const double deltaRate = in.steeringRate / parameters_.steeringRatio;
  const double A = parameters_.ackermann;
  double d1 = 1.0, d2 = 0.0;
  angle = delta;
  if (A > 0.0) {
    // Full Ackermann: tan δ_k = L tan δ / (L ∓ (T/2) tan δ), the inner wheel (left in a left
    // turn) steering more; blended with parallel steer by A. g′, g″ by the chain rule.
    const double L = parameters_.wheelbase;
    const double h = (isLeft(k) ? 0.5 : -0.5) * parameters_.track[0];
    const double t1 = std::tan(delta), tp = 1.0 + t1 * t1, tpp = 2.0 * t1 * tp;
    const double D = L - h * t1;
    const double ft = L * t1 / D, fp = L * L / (D * D), fpp = 2.0 * L * L * h / (D * D * D);
    const double full = std::atan(ft);
    const double s = 1.0 + ft * ft;
    const double g1 = fp * tp / s;
    const double g2 = (fpp * tp * tp + fp * tpp) / s - 2.0 * ft * (fp * tp) * (fp * tp) / (s * s);
    angle = delta + A * (full - delta);
    d1 = 1.0 + A * (g1 - 1.0);
    d2 = A * g2;
  }
  rate = d1 * deltaRate;
  acceleration = d2 * deltaRate * deltaRate;  // δ̈ = 0 inside a segment of the linear table
}

void VehicleModel::drivingTerms(double t, VectorRef b, VectorRef bDot, VectorRef bDdot) const {
  b.setZero();
  bDot.setZero();
  bDdot.setZero();
  for (int k = 0; k < 2; ++k) {
    double d, dd, ddd;
    steeringAngle(k, t, d, dd, ddd);
    const double s = std::sin(d), c = std::cos(d);
    b[steeringRow(k)] = -s;
    bDot[steeringRow(k)] = -c * dd;
    bDdot[steeringRow(k)] = s * dd * dd - c * ddd;
  }
}

std::vector<std::string> VehicleModel::inputNames() const {
  // The three inputs every maneuver has, then the feed-forward's a_x where the maneuver maps it
  // (inputs() writes them in this order).
  const auto& all = Maneuver::inputColumns();
  std::vector<std::string> names(all.begin(), all.begin() + kLongitudinalAccelerationInput);
  if (maneuver_->series().mapped(kLongitudinalAccelerationInput)) names.push_back(all[kLongitudinalAccelerationInput]);
  return names;
}

void VehicleModel::inputs(double t, VectorRef values) const {
  const bool feedforward = maneuver_->series().mapped(kLongitudinalAccelerationInput);
  const Eigen::Index count = feedforward ? 4 : 3;
  if (values.size() != count)
    throw InputError("model 'vehicle' has " + std::to_string(count) + " inputs, asked for " +
                     std::to_string(values.size()));
  const ManeuverInputs in = maneuver_->at(t);
  values.head<3>() << in.steering, in.driveTorque, in.brakePressure;
  if (feedforward) values[3] = in.longitudinalAcceleration;
}

VehicleModel::WheelTorques VehicleModel::wheelTorques(int k, const ManeuverInputs& in) const {
  const auto& p = parameters_;
  const auto K = static_cast<std::size_t>(k);
  WheelTorques out;
  out.drive = isFront(k) ? 0.0 : 0.5 * (in.driveTorque + p.driveTorqueBias);
  out.brake = p.brakePadFriction * in.brakePressure * p.brakePistonArea * p.brakeDiscRadius * 2.0 * brakeScale_[K];
  out.feedforward = feedforwardTorque_[K][in.longitudinalAcceleration >= 0.0 ? 0 : 1] * in.longitudinalAcceleration;
  return out;
}

void VehicleModel::setFeedforward() {
  // A measured longitudinal acceleration a_x asks the tyres for m_eq a_x along the car: the
  // whole mass plus the wheels' spin inertia seen at the contact (I_s / r²), shared by the
  // driven wheels when a_x ≥ 0 and by the brakes when a_x < 0, each wheel's share turned into a
  // torque at its static loaded radius r. Resistances (drag, rolling) are in the measurement.
  // feedforward_slip_limit fades a wheel's torque out beyond that slip (detail::feedforwardShare).
  const auto& p = parameters_;
  double equivalentMass = p.chassisMass + 4.0 * p.wheelMass;
  std::array<double, 4> radius{};
  for (int k = 0; k < 4; ++k) {
    radius[static_cast<std::size_t>(k)] = p.radius(isFront(k) ? 0 : 1) - staticDeflection(k);
    equivalentMass += p.wheelSpinInertia / (radius[static_cast<std::size_t>(k)] * radius[static_cast<std::size_t>(k)]);
  }
  for (int k = 0; k < 4; ++k) {
    const double drive = 0.5 * (isFront(k) ? p.driveFrontShare : 1.0 - p.driveFrontShare);
    const double brake = 0.5 * (isFront(k) ? p.brakeFrontShare : 1.0 - p.brakeFrontShare);
    const double perAcceleration = equivalentMass * radius[static_cast<std::size_t>(k)];
    feedforwardTorque_[static_cast<std::size_t>(k)] = {drive * perAcceleration, brake * perAcceleration};
  }
}

// ---- Initial state --------------------------------------------------------------------------

Eigen::VectorXd VehicleModel::geometricPose() const {
  const auto& p = parameters_;
  const double psi = p.initialYaw;
  const double x0 = p.initialPosition[0], y0 = p.initialPosition[1];
  // Wheel-centre heights that put every tyre at its static deflection on the local ground.
  std::array<double, 4> target{};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d& h = hardpoints_[static_cast<std::size_t>(k)];
    const double px = x0 + std::cos(psi) * h.x() - std::sin(psi) * h.y();
    const double py = y0 + std::sin(psi) * h.x() + std::cos(psi) * h.y();
    double ground = 0.0;
    Eigen::Vector3d normal;
    terrain_->query(px, py, ground, normal);
    target[static_cast<std::size_t>(k)] = ground + (p.radius(isFront(k) ? 0 : 1) - staticDeflection(k)) / normal.z();
  }
  // z0, pitch, roll by Gauss–Newton on c_z,k = z0 + (R h_k)_z, (R h)_z = −sθ hx + cθ sφ hy + cθ cφ hz
  // (independent of ψ); the travel takes up what a plane through four points cannot.
  double z0 = 0.0, th = 0.0, ph = 0.0;
  for (int k = 0; k < 4; ++k) z0 += 0.25 * (target[static_cast<std::size_t>(k)] - hardpoints_[static_cast<std::size_t>(k)].z());
  auto height = [&](int k) {
    const Eigen::Vector3d& h = hardpoints_[static_cast<std::size_t>(k)];
    return z0 - std::sin(th) * h.x() + std::cos(th) * std::sin(ph) * h.y() + std::cos(th) * std::cos(ph) * h.z();
  };
  for (int iteration = 0; iteration < 20; ++iteration) {
    Eigen::Matrix<double, 4, 3> J;
    Eigen::Vector4d r;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d& h = hardpoints_[static_cast<std::size_t>(k)];
      r[k] = height(k) - target[static_cast<std::size_t>(k)];
      J(k, 0) = 1.0;
      J(k, 1) = -std::cos(th) * h.x() - std::sin(th) * std::sin(ph) * h.y() - std::sin(th) * std::cos(ph) * h.z();
      J(k, 2) = std::cos(th) * std::cos(ph) * h.y() - std::cos(th) * std::sin(ph) * h.z();
    }
    const Eigen::Vector3d step = (J.transpose() * J).ldlt().solve(-J.transpose() * r);
    z0 += step[0];
    th += step[1];
    ph += step[2];
    if (step.norm() < 1e-15) break;
  }
  const Rotation rot(psi, th, ph);
  const Eigen::Matrix3d A = rot.d(0, 0, 0);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  const Eigen::Vector3d origin(x0, y0, z0);
  q.segment<3>(r0) = origin;
  q[yaw] = psi;
  q[pitch] = th;
  q[roll] = ph;
  q.segment<3>(u) = A.col(0);
  q.segment<3>(v) = A.col(1);
  q.segment<3>(w) = A.col(2);
  const Eigen::Vector3d e(kTravelDirection[0], kTravelDirection[1], kTravelDirection[2]);
  for (int k = 0; k < 4; ++k) {
    const double s = (height(k) - target[static_cast<std::size_t>(k)]) / A(2, 2);
    q[travel(k)] = s;
    q.segment<3>(centre(k)) = origin + A * (hardpoints_[static_cast<std::size_t>(k)] + s * e);
    double d, dd, ddd;
    steeringAngle(k, 0.0, d, dd, ddd);
    q.segment<3>(axis(k)) = -std::sin(d) * A.col(0) + std::cos(d) * A.col(1);
  }
  return q;
}

Eigen::VectorXd VehicleModel::initialPositionGuess() const {
  Eigen::VectorXd q = geometricPose();
  // Static equilibrium in the coordinates the loads decide (z, pitch, roll and the four travels;
  // x, y, yaw and the wheel angles stay): Newton on Rᵀ Q(q, 0, 0) = 0 for those entries, with the
  // tangent −Rᵀ K R (the change of R is left out: the iteration then converges linearly, fast).
  // The geometric pose is already within ~1e-5 m of it; the rest is the pitch's shift of the load
  // split and, on a slope, the travels.
  try {
    PositionSolverOptions options;
    options.linearSolver = LinearSolverChoice::dense;
    Kinematics kinematics(*this, options);
    const std::array<int, 7> dof = {2, 4, 5, 6, 7, 8, 9};  // in z: z, pitch, roll, s_fl..s_rr
    Eigen::VectorXd Q(n), zero = Eigen::VectorXd::Zero(n);
    Eigen::MatrixXd K(n, n), C(n, n);
    for (int iteration = 0; iteration < 30; ++iteration) {
      kinematics.setConfiguration(q);
      const Eigen::MatrixXd& R = kinematics.R();
      forces(q, zero, 0.0, Q);
      forceJacobians(q, zero, 0.0, K, C);
      const Eigen::VectorXd generalized = R.transpose() * Q;
      const Eigen::MatrixXd stiffness = R.transpose() * K * R;
      Eigen::Matrix<double, 7, 1> g;
      Eigen::Matrix<double, 7, 7> S;
      for (std::size_t i = 0; i < dof.size(); ++i) {
        g[static_cast<Eigen::Index>(i)] = generalized[dof[i]];
        for (std::size_t j = 0; j < dof.size(); ++j)
          S(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = stiffness(dof[i], dof[j]);
      }
      if (g.cwiseAbs().maxCoeff() < 1e-9) return q;  // in equilibrium
      // No equilibrium to find without ground support (a car in the air): keep the first guess.
      const Eigen::FullPivLU<Eigen::Matrix<double, 7, 7>> lu(S);
      if (lu.rank() < 7) break;
      const Eigen::Matrix<double, 7, 1> step = lu.solve(g);  // K Δ = Q
      if (!step.allFinite()) break;
      for (std::size_t i = 0; i < dof.size(); ++i)
        q[independent_[static_cast<std::size_t>(dof[i])]] += step[static_cast<Eigen::Index>(i)];
      if (!kinematics.solvePosition(q).converged) break;
    }
  } catch (const NumericalError&) {
  }
  return geometricPose();
}

Eigen::VectorXd VehicleModel::initialIndependentVelocity() const {
  const auto& p = parameters_;
  double ground = 0.0;
  Eigen::Vector3d normal;
  terrain_->query(p.initialPosition[0], p.initialPosition[1], ground, normal);
  const double cx = std::cos(p.initialYaw), sy = std::sin(p.initialYaw);
  Eigen::Vector3d direction(cx, sy, -(normal.x() * cx + normal.y() * sy) / normal.z());
  direction.normalize();
  Eigen::VectorXd z = Eigen::VectorXd::Zero(f);
  z.head<3>() = p.initialSpeed * direction;
  for (int k = 0; k < 4; ++k) z[10 + k] = p.initialSpeed / (p.radius(isFront(k) ? 0 : 1) - staticDeflection(k));
  return z;
}

// ---- Constraints ----------------------------------------------------------------------------

void VehicleModel::constraints(ConstVectorRef q, VectorRef phi) const {
  const Rotation rot(q[yaw], q[pitch], q[roll]);
  const Eigen::Matrix3d A = rot.d(0, 0, 0);
  phi.segment<3>(0) = segment(q, u) - A.col(0);
  phi.segment<3>(3) = segment(q, v) - A.col(1);
  phi.segment<3>(6) = segment(q, w) - A.col(2);
  const Eigen::Vector3d e(kTravelDirection[0], kTravelDirection[1], kTravelDirection[2]);
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d pk = hardpoints_[static_cast<std::size_t>(k)] + q[travel(k)] * e;
    phi.segment<3>(cornerRow(k)) = segment(q, centre(k)) - segment(q, r0) - pk.x() * segment(q, u) -
                                   pk.y() * segment(q, v) - pk.z() * segment(q, w);
    const Eigen::Vector3d ak = segment(q, axis(k));
    if (isFront(k)) {
      phi[axleRow(k)] = ak.dot(segment(q, w));
      phi[axleRow(k) + 1] = 0.5 * (ak.squaredNorm() - 1.0);
      phi[axleRow(k) + 2] = ak.dot(segment(q, u));
    } else {
      phi.segment<3>(axleRow(k)) = ak - segment(q, v);
    }
  }
}

template <class Emit>
void VehicleModel::forEachJacobianEntry(ConstVectorRef q, const double* vel, Emit&& emit) const {
  const bool jacobian = vel == nullptr;
  const Rotation rot(q[yaw], q[pitch], q[roll]);
  // Angle columns of the chassis rows: −∂R/∂α_l, or along v: −Σ_j ∂²R/∂α_l∂α_j v_j.
  std::array<Eigen::Matrix3d, 3> angleBlock;
  for (int l = 0; l < 3; ++l) {
    if (jacobian) {
      angleBlock[static_cast<std::size_t>(l)] = -rot.along({l});
    } else {
      Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
      for (int j = 0; j < 3; ++j) sum -= vel[yaw + j] * rot.along({l, j});
      angleBlock[static_cast<std::size_t>(l)] = sum;
    }
  }
  for (int i = 0; i < 3; ++i)       // u, v, w
    for (int r = 0; r < 3; ++r) {   // component
      const int row = 3 * i + r;
      emit(row, u + 3 * i + r, jacobian ? 1.0 : 0.0);
      for (int l = 0; l < 3; ++l) emit(row, yaw + l, angleBlock[static_cast<std::size_t>(l)](r, i));
    }
  const double* x = jacobian ? q.data() : vel;  // the vector the entries are linear in
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d& h = hardpoints_[static_cast<std::size_t>(k)];
    const double s = q[travel(k)];
    const double sd = jacobian ? 0.0 : vel[travel(k)];
    const double* e = kTravelDirection;
    for (int r = 0; r < 3; ++r) {
      const int row = cornerRow(k) + r;
      emit(row, centre(k) + r, jacobian ? 1.0 : 0.0);
      emit(row, r0 + r, jacobian ? -1.0 : 0.0);
      emit(row, u + r, jacobian ? -(h.x() + s * e[0]) : -sd * e[0]);
      emit(row, v + r, jacobian ? -(h.y() + s * e[1]) : -sd * e[1]);
      emit(row, w + r, jacobian ? -(h.z() + s * e[2]) : -sd * e[2]);
      emit(row, travel(k), -(e[0] * x[u + r] + e[1] * x[v + r] + e[2] * x[w + r]));
    }
    const int row = axleRow(k);
    if (isFront(k)) {
      for (int j = 0; j < 3; ++j) emit(row, axis(k) + j, x[w + j]);
      for (int j = 0; j < 3; ++j) emit(row, w + j, x[axis(k) + j]);
      for (int j = 0; j < 3; ++j) emit(row + 1, axis(k) + j, x[axis(k) + j]);
      for (int j = 0; j < 3; ++j) emit(row + 2, axis(k) + j, x[u + j]);
      for (int j = 0; j < 3; ++j) emit(row + 2, u + j, x[axis(k) + j]);
    } else {
      for (int r = 0; r < 3; ++r) {
        emit(row + r, axis(k) + r, jacobian ? 1.0 : 0.0);
        emit(row + r, v + r, jacobian ? -1.0 : 0.0);
      }
    }
  }
}

void VehicleModel::constraintJacobian(ConstVectorRef q, MatrixRef J) const {
  J.setZero();
  forEachJacobianEntry(q, nullptr, [&](int r, int c, double value) { J(r, c) = value; });
}

void VehicleModel::constraintJacobianDot(ConstVectorRef q, ConstVectorRef vel, MatrixRef out) const {
  out.setZero();
  forEachJacobianEntry(q, vel.data(), [&](int r, int c, double value) { out(r, c) = value; });
}

void VehicleModel::constraintJacobianValues(ConstVectorRef q, VectorRef values) const {
  Eigen::Index i = 0;
  forEachJacobianEntry(q, nullptr, [&](int, int, double value) { values[i++] = value; });
}

void VehicleModel::constraintJacobianDotValues(ConstVectorRef q, ConstVectorRef vel, VectorRef values) const {
  Eigen::Index i = 0;
  forEachJacobianEntry(q, vel.data(), [&](int, int, double value) { values[i++] = value; });
}

void VehicleModel::constraintJacobianDotTimesVelocity(ConstVectorRef q, ConstVectorRef qp, VectorRef out) const {
  const Rotation rot(q[yaw], q[pitch], q[roll]);
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // Σ_lj ∂²R/∂α_l∂α_j α̇_l α̇_j
  for (int l = 0; l < 3; ++l)
    for (int j = 0; j < 3; ++j) second += qp[yaw + l] * qp[yaw + j] * rot.along({l, j});
  for (int i = 0; i < 3; ++i) out.segment<3>(3 * i) = -second.col(i);
  const double* e = kTravelDirection;
  for (int k = 0; k < 4; ++k) {
    const double sd = qp[travel(k)];
    out.segment<3>(cornerRow(k)) =
        -2.0 * sd * (e[0] * segment(qp, u) + e[1] * segment(qp, v) + e[2] * segment(qp, w));
    const Eigen::Vector3d ad = segment(qp, axis(k));
    if (isFront(k)) {
      out[axleRow(k)] = 2.0 * ad.dot(segment(qp, w));
      out[axleRow(k) + 1] = ad.squaredNorm();
      out[axleRow(k) + 2] = 2.0 * ad.dot(segment(qp, u));
    } else {
      out.segment<3>(axleRow(k)).setZero();
    }
  }
}

void VehicleModel::velocityTermJacobian(ConstVectorRef q, ConstVectorRef qp, MatrixRef out) const {
  out.setZero();
  const Rotation rot(q[yaw], q[pitch], q[roll]);
  for (int c = 0; c < 3; ++c) {
    Eigen::Matrix3d third = Eigen::Matrix3d::Zero();
    for (int l = 0; l < 3; ++l)
      for (int j = 0; j < 3; ++j) third += qp[yaw + l] * qp[yaw + j] * rot.along({l, j, c});
    for (int i = 0; i < 3; ++i) out.block<3, 1>(3 * i, yaw + c) = -third.col(i);
  }
}

// ---- Mass matrix ----------------------------------------------------------------------------

template <class Add>
void VehicleModel::addMass(ConstVectorRef q, Add&& add) const {
  const auto& p = parameters_;
  for (int i = 0; i < 3; ++i) add(r0 + i, r0 + i, p.chassisMass);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c) add(u + 3 * a + c, u + 3 * b + c, secondMoments_(a, b));
  const Eigen::Vector3d wk = segment(q, w);
  const double Is = p.wheelSpinInertia;
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < 3; ++i) {
      add(centre(k) + i, centre(k) + i, p.wheelMass);
      add(axis(k) + i, axis(k) + i, p.wheelTransverseInertia);
    }
    // Spin: I_s B Bᵀ, B = 1 on θ_k and a_k × w on w.
    const Eigen::Vector3d nk = segment(q, axis(k)).cross(wk);
    const int th = wheelAngle(k);
    add(th, th, Is);
    for (int i = 0; i < 3; ++i) {
      add(th, w + i, Is * nk[i]);
      add(w + i, th, Is * nk[i]);
      for (int j = 0; j < 3; ++j) add(w + i, w + j, Is * nk[i] * nk[j]);
    }
  }
}

void VehicleModel::massMatrix(ConstVectorRef q, MatrixRef M) const {
  M.setZero();
  addMass(q, [&](int r, int c, double value) { M(r, c) += value; });
}

void VehicleModel::massMatrixValues(ConstVectorRef q, VectorRef values) const {
  values.setZero();
  addMass(q, [&](int r, int c, double value) { values[massSlot_[static_cast<std::size_t>(r * n + c)]] += value; });
}

// ---- Forces ---------------------------------------------------------------------------------

namespace {

detail::CornerConstants cornerConstants(const VehicleParameters& p, const Terrain& terrain, const TyreModel& tyre,
                                        const ContactKinematics& contact) {
  detail::CornerConstants k;
  k.radius = p.wheelRadius[0];
  k.radialStiffness = p.tyreRadialStiffness;
  k.radialDamping = p.tyreRadialDamping;
  k.rollingResistance = p.rollingResistance;
  k.wheelSpeedScale = p.wheelSpeedRegularization;
  k.spinInertia = p.wheelSpinInertia;
  k.feedforwardSlipLimit = p.feedforwardSlipLimit;
  k.terrain = &terrain;
  k.tyre = &tyre;
  k.contact = &contact;
  return k;
}

/// The constants of the corners of each axle (0 front, 1 rear): radius and tyre per axle.
using AxleConstants = std::array<detail::CornerConstants, 2>;

AxleConstants cornerConstants(const VehicleParameters& p, const Terrain& terrain,
                              const std::array<std::shared_ptr<const TyreModel>, 2>& tyres,
                              const ContactKinematics& contact) {
  AxleConstants out;
  for (int axle = 0; axle < 2; ++axle) {
    auto& k = out[static_cast<std::size_t>(axle)];
    k = cornerConstants(p, terrain, *tyres[static_cast<std::size_t>(axle)], contact);
    k.radius = p.radius(axle);
  }
  return out;
}

std::size_t axleOf(int k) { return isFront(k) ? 0 : 1; }

void addQ(VectorRef Q, int i, const detail::V3<double>& f) {
  Q[i] += f.x;
  Q[i + 1] += f.y;
  Q[i + 2] += f.z;
}

}  // namespace

void VehicleModel::forces(ConstVectorRef q, ConstVectorRef qp, double t, VectorRef Q) const {
  const auto& p = parameters_;
  Q.setZero();
  Q[r0 + 2] += p.chassisMass * p.gravity;
  const double drag = 0.5 * p.airDensity * p.dragCoefficient * p.frontalArea;
  const Eigen::Vector3d velocity = segment(qp, r0);
  Q.segment<3>(r0) -= drag * velocity.norm() * velocity;
  const auto constants = cornerConstants(p, *terrain_, tyres_, *contact_);
  const auto wq = v3(q, w), wd = v3(qp, w);
  const ManeuverInputs in = maneuver_->at(t);
  for (int k = 0; k < 4; ++k) {
    const auto K = static_cast<std::size_t>(k);
    const WheelTorques torque = wheelTorques(k, in);
    Q[centre(k) + 2] += p.wheelMass * p.gravity;
    Q[travel(k)] += preload_[K] - springRate_[K] * q[travel(k)] - damperRate_[K] * qp[travel(k)];
    const auto corner = detail::cornerForces<double>(constants[axleOf(k)], v3(q, centre(k)), v3(q, axis(k)), wq,
                                                     v3(qp, centre(k)), v3(qp, axis(k)), wd, qp[wheelAngle(k)],
                                                     torque.drive, torque.brake, torque.feedforward, nullptr);
    addQ(Q, centre(k), corner.onCentre);
    addQ(Q, axis(k), corner.onAxis);
    addQ(Q, w, corner.onZ);
    Q[wheelAngle(k)] += corner.onAngle;
  }
}

template <class AddK, class AddC>
void VehicleModel::addForceJacobians(ConstVectorRef q, ConstVectorRef qp, double t, AddK&& addK, AddC&& addC) const {
  const auto& p = parameters_;
  const double drag = 0.5 * p.airDensity * p.dragCoefficient * p.frontalArea;
  const Eigen::Vector3d velocity = segment(qp, r0);
  const double speed = velocity.norm();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      addK(r0 + i, r0 + j, 0.0);
      // −∂(−k|v|v)/∂v = k(|v| 1 + v vᵀ/|v|)
      addC(r0 + i, r0 + j,
           speed > 0.0 ? drag * ((i == j ? speed : 0.0) + velocity[i] * velocity[j] / speed) : 0.0);
    }
  const auto constants = cornerConstants(p, *terrain_, tyres_, *contact_);
  using D = detail::CornerDual;
  auto variables = [](ConstVectorRef x, int index, int first) {
    return detail::V3<D>{D::variable(x[index], first), D::variable(x[index + 1], first + 1),
                         D::variable(x[index + 2], first + 2)};
  };
  const auto wq = variables(q, w, 6), wd = variables(qp, w, 15);
  const ManeuverInputs in = maneuver_->at(t);
  for (int k = 0; k < 4; ++k) {
    const auto K = static_cast<std::size_t>(k);
    const WheelTorques torque = wheelTorques(k, in);
    addK(travel(k), travel(k), springRate_[K]);
    addC(travel(k), travel(k), damperRate_[K]);
    const auto corner = detail::cornerForces<D>(constants[axleOf(k)], variables(q, centre(k), 0), variables(q, axis(k), 3), wq,
                                                variables(qp, centre(k), 9), variables(qp, axis(k), 12), wd,
                                                D::variable(qp[wheelAngle(k)], 18), torque.drive, torque.brake,
                                                torque.feedforward, nullptr);
    const auto rows = cornerRows(k);
    const D* outputs[10] = {&corner.onCentre.x, &corner.onCentre.y, &corner.onCentre.z,
                            &corner.onAxis.x,   &corner.onAxis.y,   &corner.onAxis.z,
                            &corner.onZ.x,      &corner.onZ.y,      &corner.onZ.z,
                            &corner.onAngle};
    for (int i = 0; i < 10; ++i) {
      const D& output = *outputs[i];
      const int row = rows[static_cast<std::size_t>(i)];
      for (int j = 0; j < 9; ++j) addK(row, rows[static_cast<std::size_t>(j)], -output.derivative(j));
      for (int j = 0; j < 10; ++j) addC(row, rows[static_cast<std::size_t>(j)], -output.derivative(9 + j));
    }
  }
}

void VehicleModel::forceJacobians(ConstVectorRef q, ConstVectorRef qp, double t, MatrixRef K, MatrixRef C) const {
  K.setZero();
  C.setZero();
  addForceJacobians(
      q, qp, t, [&](int r, int c, double value) { K(r, c) += value; },
      [&](int r, int c, double value) { C(r, c) += value; });
}

void VehicleModel::forceJacobianValues(ConstVectorRef q, ConstVectorRef qp, double t, VectorRef kValues,
                                       VectorRef cValues) const {
  kValues.setZero();
  cValues.setZero();
  addForceJacobians(
      q, qp, t, [&](int r, int c, double value) { kValues[forceSlot_[static_cast<std::size_t>(r * n + c)]] += value; },
      [&](int r, int c, double value) { cValues[forceSlot_[static_cast<std::size_t>(r * n + c)]] += value; });
}

double VehicleModel::potentialEnergy(ConstVectorRef q) const {
  const auto& p = parameters_;
  double V = -p.chassisMass * p.gravity * q[r0 + 2];
  const auto constants = cornerConstants(p, *terrain_, tyres_, *contact_);
  for (int k = 0; k < 4; ++k) {
    const auto K = static_cast<std::size_t>(k);
    const double s = q[travel(k)];
    V += -p.wheelMass * p.gravity * q[centre(k) + 2] - preload_[K] * s + 0.5 * springRate_[K] * s * s;
    const double delta = detail::deflection<double>(constants[axleOf(k)], v3(q, centre(k)), v3(q, axis(k))).delta;
    if (delta > 0.0) V += 0.5 * p.tyreRadialStiffness * delta * delta;
  }
  return V;
}

// ---- Bodies, outputs ------------------------------------------------------------------------

std::vector<SpatialBody> VehicleModel::spatialBodies() const { return {{"chassis", r0, u, v, w}}; }

CornerState VehicleModel::cornerState(int k, ConstVectorRef q, ConstVectorRef qp) const {
  const auto constants = cornerConstants(parameters_, *terrain_, tyres_, *contact_);
  detail::CornerDiagnostics d;
  detail::cornerForces<double>(constants[axleOf(k)], v3(q, centre(k)), v3(q, axis(k)), v3(q, w), v3(qp, centre(k)),
                               v3(qp, axis(k)), v3(qp, w), qp[wheelAngle(k)], 0.0, 0.0, 0.0, &d);
  CornerState s;
  s.deflection_m = d.deflection;
  s.load_N = d.load;
  s.longitudinalSlip = d.slip;
  s.slipAngle_rad = d.angle;
  s.camber_rad = d.camber;
  s.longitudinalForce_N = d.fx;
  s.lateralForce_N = d.fy;
  s.wheelSpeed_rad_s = d.spin;
  s.contactPoint = d.contactPoint;
  return s;
}

namespace {
constexpr const char* kCornerOutputs[] = {"suspension_{}_m",        "tyre_load_{}_N",       "wheel_speed_{}_rad_s",
                                          "longitudinal_slip_{}",   "slip_angle_{}_rad",    "tyre_force_x_{}_N",
                                          "tyre_force_y_{}_N"};
constexpr int kChassisOutputs = 7;
}  // namespace

std::vector<std::string> VehicleModel::outputNames() const {
  std::vector<std::string> names = {"speed_m_s",
                                    "yaw_rate_rad_s",
                                    "sideslip_rad",
                                    "longitudinal_acceleration_m_s2",
                                    "lateral_acceleration_m_s2",
                                    "steering_fl_rad",
                                    "steering_fr_rad"};
  for (const char* pattern : kCornerOutputs)
    for (const char* corner : kCornerNames) {
      std::string name(pattern);
      name.replace(name.find("{}"), 2, corner);
      names.push_back(name);
    }
  return names;
}

void VehicleModel::outputs(ConstVectorRef q, ConstVectorRef qp, ConstVectorRef qpp, double t, VectorRef values) const {
  const auto expected = static_cast<Eigen::Index>(kChassisOutputs + 4 * std::size(kCornerOutputs));
  if (values.size() != expected)
    throw InputError("model 'vehicle' has " + std::to_string(expected) + " outputs, asked for " +
                     std::to_string(values.size()));
  const Eigen::Vector3d velocity = segment(qp, r0), ux = segment(q, u), vy = segment(q, v);
  const double speed = std::hypot(velocity.x(), velocity.y());
  values[0] = speed;
  values[1] = segment(qp, u).dot(vy);  // body z angular velocity ω_z = u̇·v
  // Sideslip: from the horizontal heading to the horizontal velocity, positive to the left.
  const double heading = std::atan2(ux.y(), ux.x());
  values[2] = speed > 1e-6 ? std::remainder(std::atan2(velocity.y(), velocity.x()) - heading, 2.0 * std::numbers::pi) : 0.0;
  values[3] = segment(qpp, r0).dot(ux);
  values[4] = segment(qpp, r0).dot(vy);
  double d, dd, ddd;
  steeringAngle(0, t, d, dd, ddd);
  values[5] = d;
  steeringAngle(1, t, d, dd, ddd);
  values[6] = d;
  for (int k = 0; k < 4; ++k) {
    const CornerState s = cornerState(k, q, qp);
    const double perCorner[7] = {q[travel(k)],        s.load_N,         s.wheelSpeed_rad_s,    s.longitudinalSlip,
                                 s.slipAngle_rad,     s.longitudinalForce_N, s.lateralForce_N};
    for (int i = 0; i < 7; ++i) values[kChassisOutputs + 4 * i + k] = perCorner[i];
  }
}

// ---- Model errors ---------------------------------------------------------------------------

std::unique_ptr<Model> VehicleModel::withErrors(const ModelErrors& errors) const {
  using Kind = ModelErrors::Kind;
  for (Kind kind : {Kind::barLength, Kind::constantTorque})
    if (errors.has(kind))
      throw InputError("model 'vehicle' has no " +
                       std::string(kind == Kind::barLength ? "bar length" : "constant torque") +
                       ", so the model error '" + ModelErrors::name(kind) + "' cannot be applied to it");
  VehicleParameters p = parameters_;
  const double s = errors.scale;
  if (errors.has(Kind::gravity)) p.gravity += 1.0 * s;
  if (errors.has(Kind::initialPosition)) {
    p.initialPosition[0] += 1.0 * s;
    p.initialPosition[1] += 1.0 * s;
    p.initialYaw += 0.05 * s;
  }
  if (errors.has(Kind::initialVelocity)) p.initialSpeed += 1.0 * s;
  if (errors.has(Kind::mass)) p.chassisMass *= 1.0 + s / 10.0;
  if (errors.has(Kind::dampingRemoved))
    for (double& c : p.suspensionDamping) c *= 1.0 - s;
  if (errors.has(Kind::dampingAdded))
    for (double& c : p.suspensionDamping) c += 250.0 * s;
  for (double c : p.suspensionDamping)
    if (!(c >= 0.0))
      throw InputError("model 'vehicle': the model errors leave a negative suspension damping (scale " +
                       std::to_string(s) + ")");
  if (!(p.chassisMass > 0.0))
    throw InputError("model 'vehicle': the model errors leave a non-positive chassis mass (scale " +
                     std::to_string(s) + ")");
  return std::unique_ptr<Model>(new VehicleModel(p, maneuver_, terrain_, tyres_));
}

}  // namespace mbobs::vehicle

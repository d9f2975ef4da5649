#include "pendulum_chain.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "mbobs/json_reader.hpp"
#include "pendulum_chain_parameters.hpp"

namespace mbobs::models {

namespace {

constexpr int kMaxLinks = 4096;

int xIndex(int k) { return 3 * k; }
int yIndex(int k) { return 3 * k + 1; }
int angleIndex(int k) { return 3 * k + 2; }

// prefix + number (spelled out: GCC 12 warns wrongly about "x" + std::to_string(i)).
std::string indexed(const char* prefix, int number) {
  std::string out(prefix);
  out += std::to_string(number);
  return out;
}

bool usesYBranch(double angle) { return std::abs(std::sin(angle)) < 0.7; }

// One number for every link, or an array with one number per link.
std::vector<double> perLink(JsonReader& r, const std::string& key, const std::vector<double>& fallback,
                            int count) {
  if (!r.has(key)) return fallback;
  const nlohmann::json& raw = r.value(key);
  const std::string expected = ": expected a number or an array of " + std::to_string(count) + " numbers";
  if (raw.is_number()) return std::vector<double>(static_cast<std::size_t>(count), raw.get<double>());
  if (!raw.is_array() || raw.size() != static_cast<std::size_t>(count))
    throw InputError(r.locationOf(key) + expected);
  std::vector<double> out;
  for (const auto& item : raw) {
    if (!item.is_number()) throw InputError(r.locationOf(key) + expected);
    out.push_back(item.get<double>());
  }
  return out;
}

void requirePositive(const std::vector<double>& values, JsonReader& r, const std::string& key) {
  for (double v : values)
    if (!(v > 0.0) || !std::isfinite(v)) throw InputError(r.locationOf(key) + ": expected positive values");
}

void requireFinite(const std::vector<double>& values, JsonReader& r, const std::string& key) {
  for (double v : values)
    if (!std::isfinite(v)) throw InputError(r.locationOf(key) + ": expected finite values");
}

// Sum of (row, col, value) contributions into a pattern (column-major order) and its values.
void toPattern(const std::map<std::pair<int, int>, double>& entries, int n, SparsityPattern& pattern,
               Eigen::VectorXd& values) {
  pattern = SparsityPattern();
  pattern.rows = pattern.cols = n;
  values.resize(static_cast<Eigen::Index>(entries.size()));
  Eigen::Index k = 0;
  for (const auto& [key, value] : entries) {  // ordered by (col, row)
    pattern.add(key.second, key.first);
    values[k++] = value;
  }
}

}  // namespace

PendulumChainParameters::PendulumChainParameters(int linkCount)
    : links(linkCount),
      lengths(static_cast<std::size_t>(linkCount), 1.0),
      masses(static_cast<std::size_t>(linkCount), 1.0),
      initialAngles(static_cast<std::size_t>(linkCount), -std::numbers::pi / 2.0 + 0.3),
      initialAngularVelocities(static_cast<std::size_t>(linkCount), 0.0) {}

PendulumChainParameters PendulumChainParameters::fromJson(const nlohmann::json& j) {
  JsonReader r(j, "pendulum-chain parameters");
  r.declare(kPendulumChainParameters);
  const int links = r.integer("links", PendulumChainParameters().links);
  if (links < 1 || links > kMaxLinks)
    throw InputError(r.locationOf("links") + ": expected an integer from 1 to " +
                     std::to_string(kMaxLinks) + ", got " + std::to_string(links));
  PendulumChainParameters p(links);
  const auto fixed = r.numbers("fixed_point_m", {p.fixedPoint.x(), p.fixedPoint.y()}, 2);
  p.fixedPoint = {fixed[0], fixed[1]};
  p.lengths = perLink(r, "link_lengths_m", p.lengths, links);
  requirePositive(p.lengths, r, "link_lengths_m");
  p.masses = perLink(r, "link_masses_kg", p.masses, links);
  requirePositive(p.masses, r, "link_masses_kg");
  p.gravity = r.number("gravity_m_s2", p.gravity);
  p.jointStiffness = r.nonNegativeNumber("joint_stiffness_N_m_rad", p.jointStiffness);
  p.jointDamping = r.nonNegativeNumber("joint_damping_N_m_s_rad", p.jointDamping);
  p.initialAngles = perLink(r, "initial_angles_rad", p.initialAngles, links);
  requireFinite(p.initialAngles, r, "initial_angles_rad");
  p.initialAngularVelocities =
      perLink(r, "initial_angular_velocities_rad_s", p.initialAngularVelocities, links);
  requireFinite(p.initialAngularVelocities, r, "initial_angular_velocities_rad_s");
  r.finish();
  return p;
}

nlohmann::json PendulumChainParameters::toJson() const {
  return {{"links", links},
          {"fixed_point_m", {fixedPoint.x(), fixedPoint.y()}},
          {"link_lengths_m", lengths},
          {"link_masses_kg", masses},
          {"gravity_m_s2", gravity},
          {"joint_stiffness_N_m_rad", jointStiffness},
          {"joint_damping_N_m_s_rad", jointDamping},
          {"initial_angles_rad", initialAngles},
          {"initial_angular_velocities_rad_s", initialAngularVelocities}};
}

PendulumChain::PendulumChain(PendulumChainParameters parameters)
    : parameters_(std::move(parameters)), links_(parameters_.links) {
  const auto count = static_cast<std::size_t>(links_);
  if (links_ < 1 || parameters_.lengths.size() != count || parameters_.masses.size() != count ||
      parameters_.initialAngles.size() != count || parameters_.initialAngularVelocities.size() != count)
    throw InputError("pendulum-chain: every per-link parameter needs one value per link (" +
                     std::to_string(links_) + ")");
  for (int k = 0; k < links_; ++k) independent_.push_back(angleIndex(k));
  setDependentIndices();
  const int n = coordinateCount();

  // Uniform slender rods (García de Jalón & Bayo 1994): m/3·I on the moving end of the rod at the
  // pivot, and m/6·[2I I; I 2I] on the two ends of every other rod. Angles carry no mass.
  std::map<std::pair<int, int>, double> mass;  // key (col, row)
  auto addMass = [&](int r, int c, double v) { mass[{c, r}] += v; };
  for (int k = 0; k < links_; ++k) {
    const double m = parameters_.masses[static_cast<std::size_t>(k)];
    addMass(xIndex(k), xIndex(k), m / 3.0);
    addMass(yIndex(k), yIndex(k), m / 3.0);
    if (k > 0) {
      addMass(xIndex(k - 1), xIndex(k - 1), m / 3.0);
      addMass(yIndex(k - 1), yIndex(k - 1), m / 3.0);
      addMass(xIndex(k - 1), xIndex(k), m / 6.0);
      addMass(xIndex(k), xIndex(k - 1), m / 6.0);
      addMass(yIndex(k - 1), yIndex(k), m / 6.0);
      addMass(yIndex(k), yIndex(k - 1), m / 6.0);
    }
  }
  toPattern(mass, n, massPattern_, massValues_);

  // K and C act on the angles only: a path Laplacian over the joints between links, plus the
  // pivot joint's damper on θ1.
  std::map<std::pair<int, int>, double> stiffness, damping;
  const double kappa = parameters_.jointStiffness, c = parameters_.jointDamping;
  for (int k = 0; k < links_; ++k) {
    stiffness[{angleIndex(k), angleIndex(k)}] += 0.0;
    damping[{angleIndex(k), angleIndex(k)}] += 0.0;
  }
  damping[{angleIndex(0), angleIndex(0)}] += c;
  for (int k = 1; k < links_; ++k) {
    const int a = angleIndex(k - 1), b = angleIndex(k);
    for (auto* target : {&stiffness, &damping}) {
      const double value = target == &stiffness ? kappa : c;
      (*target)[{a, a}] += value;
      (*target)[{b, b}] += value;
      (*target)[{a, b}] -= value;
      (*target)[{b, a}] -= value;
    }
  }
  toPattern(stiffness, n, forcePattern_, stiffnessValues_);
  SparsityPattern samePattern;
  toPattern(damping, n, samePattern, dampingValues_);
}

std::vector<std::string> PendulumChain::coordinateNames() const {
  std::vector<std::string> names;
  for (int k = 1; k <= links_; ++k) {
    names.push_back(indexed("x", k));
    names.push_back(indexed("y", k));
    names.push_back(indexed("theta", k));
  }
  return names;
}

Eigen::VectorXd PendulumChain::initialPositionGuess() const {
  Eigen::VectorXd q(coordinateCount());
  Eigen::Vector2d point = parameters_.fixedPoint;
  for (int k = 0; k < links_; ++k) {
    const double angle = parameters_.initialAngles[static_cast<std::size_t>(k)];
    point += parameters_.lengths[static_cast<std::size_t>(k)] * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    q[xIndex(k)] = point.x();
    q[yIndex(k)] = point.y();
    q[angleIndex(k)] = angle;
  }
  return q;
}

Eigen::VectorXd PendulumChain::initialIndependentVelocity() const {
  return Eigen::Map<const Eigen::VectorXd>(parameters_.initialAngularVelocities.data(), links_);
}

void PendulumChain::massMatrix(ConstVectorRef, MatrixRef M) const {
  M.setZero();
  for (std::size_t k = 0; k < massPattern_.size(); ++k)
    M(massPattern_.row[k], massPattern_.col[k]) = massValues_[static_cast<Eigen::Index>(k)];
}

void PendulumChain::constraints(ConstVectorRef q, VectorRef phi) const {
  const auto& p = parameters_;
  for (int k = 0; k < links_; ++k) {
    const double px = k > 0 ? q[xIndex(k - 1)] : p.fixedPoint.x();
    const double py = k > 0 ? q[yIndex(k - 1)] : p.fixedPoint.y();
    const double dx = q[xIndex(k)] - px, dy = q[yIndex(k)] - py;
    const double L = p.lengths[static_cast<std::size_t>(k)], angle = q[angleIndex(k)];
    phi[2 * k] = dx * dx + dy * dy - L * L;
    phi[2 * k + 1] = usesYBranch(angle) ? dy - L * std::sin(angle) : dx - L * std::cos(angle);
  }
}

template <class Emit>
void PendulumChain::forEachJacobianEntry(ConstVectorRef q, const double* v, Emit&& emit) const {
  const auto& p = parameters_;
  for (int k = 0; k < links_; ++k) {
    const bool first = k == 0;
    const double L = p.lengths[static_cast<std::size_t>(k)], angle = q[angleIndex(k)];
    const bool yBranch = usesYBranch(angle);
    const int r = 2 * k;
    double ax, ay, ex, ey, et;  // distance row (x, y of Pk) and angle row (x, y, θ)
    if (v == nullptr) {
      const double px = first ? p.fixedPoint.x() : q[xIndex(k - 1)];
      const double py = first ? p.fixedPoint.y() : q[yIndex(k - 1)];
      ax = 2.0 * (q[xIndex(k)] - px);
      ay = 2.0 * (q[yIndex(k)] - py);
      ex = yBranch ? 0.0 : 1.0;
      ey = yBranch ? 1.0 : 0.0;
      et = yBranch ? -L * std::cos(angle) : L * std::sin(angle);
    } else {
      ax = 2.0 * (v[xIndex(k)] - (first ? 0.0 : v[xIndex(k - 1)]));
      ay = 2.0 * (v[yIndex(k)] - (first ? 0.0 : v[yIndex(k - 1)]));
      ex = ey = 0.0;
      et = L * (yBranch ? std::sin(angle) : std::cos(angle)) * v[angleIndex(k)];
    }
    emit(r, xIndex(k), ax);
    emit(r, yIndex(k), ay);
    if (!first) {
      emit(r, xIndex(k - 1), -ax);
      emit(r, yIndex(k - 1), -ay);
    }
    emit(r + 1, xIndex(k), ex);
    emit(r + 1, yIndex(k), ey);
    if (!first) {
      emit(r + 1, xIndex(k - 1), -ex);
      emit(r + 1, yIndex(k - 1), -ey);
    }
    emit(r + 1, angleIndex(k), et);
  }
}

void PendulumChain::constraintJacobian(ConstVectorRef q, MatrixRef J) const {
  J.setZero();
  forEachJacobianEntry(q, nullptr, [&](int r, int c, double value) { J(r, c) = value; });
}

void PendulumChain::constraintJacobianDot(ConstVectorRef q, ConstVectorRef v, MatrixRef out) const {
  out.setZero();
  forEachJacobianEntry(q, v.data(), [&](int r, int c, double value) { out(r, c) = value; });
}

void PendulumChain::constraintJacobianDotTimesVelocity(ConstVectorRef q, ConstVectorRef qp,
                                                       VectorRef out) const {
  for (int k = 0; k < links_; ++k) {
    const double dvx = qp[xIndex(k)] - (k > 0 ? qp[xIndex(k - 1)] : 0.0);
    const double dvy = qp[yIndex(k)] - (k > 0 ? qp[yIndex(k - 1)] : 0.0);
    const double angle = q[angleIndex(k)], rate = qp[angleIndex(k)];
    const double L = parameters_.lengths[static_cast<std::size_t>(k)];
    out[2 * k] = 2.0 * (dvx * dvx + dvy * dvy);
    out[2 * k + 1] = L * rate * rate * (usesYBranch(angle) ? std::sin(angle) : std::cos(angle));
  }
}

void PendulumChain::velocityTermJacobian(ConstVectorRef q, ConstVectorRef qp, MatrixRef out) const {
  out.setZero();
  for (int k = 0; k < links_; ++k) {
    const double angle = q[angleIndex(k)], rate = qp[angleIndex(k)];
    const double L = parameters_.lengths[static_cast<std::size_t>(k)];
    out(2 * k + 1, angleIndex(k)) =
        L * rate * rate * (usesYBranch(angle) ? std::cos(angle) : -std::sin(angle));
  }
}

void PendulumChain::forces(ConstVectorRef q, ConstVectorRef qp, double, VectorRef Q) const {
  const auto& p = parameters_;
  Q.setZero();
  for (int k = 0; k < links_; ++k) {
    const double halfWeight = 0.5 * p.gravity * p.masses[static_cast<std::size_t>(k)];
    Q[yIndex(k)] += halfWeight;
    if (k > 0) Q[yIndex(k - 1)] += halfWeight;
  }
  Q[angleIndex(0)] -= p.jointDamping * qp[angleIndex(0)];
  for (int k = 1; k < links_; ++k) {
    const int a = angleIndex(k - 1), b = angleIndex(k);
    const double torque = p.jointStiffness * (q[b] - q[a]) + p.jointDamping * (qp[b] - qp[a]);
    Q[b] -= torque;
    Q[a] += torque;
  }
}

void PendulumChain::forceJacobians(ConstVectorRef, ConstVectorRef, double, MatrixRef K, MatrixRef C) const {
  K.setZero();
  C.setZero();
  for (std::size_t k = 0; k < forcePattern_.size(); ++k) {
    K(forcePattern_.row[k], forcePattern_.col[k]) = stiffnessValues_[static_cast<Eigen::Index>(k)];
    C(forcePattern_.row[k], forcePattern_.col[k]) = dampingValues_[static_cast<Eigen::Index>(k)];
  }
}

double PendulumChain::potentialEnergy(ConstVectorRef q) const {
  const auto& p = parameters_;
  double V = 0.0;
  for (int k = 0; k < links_; ++k) {
    const double startY = k > 0 ? q[yIndex(k - 1)] : p.fixedPoint.y();
    V -= 0.5 * p.gravity * p.masses[static_cast<std::size_t>(k)] * (startY + q[yIndex(k)]);
    if (k > 0) {
      const double relative = q[angleIndex(k)] - q[angleIndex(k - 1)];
      V += 0.5 * p.jointStiffness * relative * relative;
    }
  }
  return V;
}

std::vector<PlanarBody> PendulumChain::planarBodies() const {
  std::vector<PlanarBody> bodies;
  PlanarPoint previous{true, -1, -1, parameters_.fixedPoint};
  for (int k = 0; k < links_; ++k) {
    PlanarPoint end{false, xIndex(k), yIndex(k), Eigen::Vector2d::Zero()};
    bodies.push_back({indexed("link", k + 1), previous, end, angleIndex(k)});
    previous = end;
  }
  return bodies;
}

SparsityPattern PendulumChain::constraintJacobianPattern() const {
  SparsityPattern pattern;
  pattern.rows = constraintCount();
  pattern.cols = coordinateCount();
  forEachJacobianEntry(initialPositionGuess(), nullptr, [&](int r, int c, double) { pattern.add(r, c); });
  return pattern;
}

SparsityPattern PendulumChain::massMatrixPattern() const { return massPattern_; }
SparsityPattern PendulumChain::forceJacobianPattern() const { return forcePattern_; }

void PendulumChain::constraintJacobianValues(ConstVectorRef q, VectorRef values) const {
  Eigen::Index k = 0;
  forEachJacobianEntry(q, nullptr, [&](int, int, double value) { values[k++] = value; });
}

void PendulumChain::constraintJacobianDotValues(ConstVectorRef q, ConstVectorRef v,
                                                VectorRef values) const {
  Eigen::Index k = 0;
  forEachJacobianEntry(q, v.data(), [&](int, int, double value) { values[k++] = value; });
}

void PendulumChain::massMatrixValues(ConstVectorRef, VectorRef values) const { values = massValues_; }

void PendulumChain::forceJacobianValues(ConstVectorRef, ConstVectorRef, double, VectorRef kValues,
                                        VectorRef cValues) const {
  kValues = stiffnessValues_;
  cValues = dampingValues_;
}

std::unique_ptr<Model> PendulumChain::withErrors(const ModelErrors& errors) const {
  using Kind = ModelErrors::Kind;
  if (errors.has(Kind::constantTorque))
    throw InputError("model 'pendulum-chain' has no constant torque, so the model error '" +
                     ModelErrors::name(Kind::constantTorque) + "' cannot be applied to it");
  PendulumChainParameters p = parameters_;
  const double s = errors.scale;
  if (errors.has(Kind::gravity)) p.gravity += 1.0 * s;
  if (errors.has(Kind::initialPosition))
    for (double& angle : p.initialAngles) angle += s * std::numbers::pi / 16.0;
  if (errors.has(Kind::initialVelocity))
    for (double& rate : p.initialAngularVelocities) rate += 10.0 * s;
  if (errors.has(Kind::dampingRemoved)) p.jointDamping -= s * p.jointDamping;
  if (errors.has(Kind::dampingAdded)) p.jointDamping += 10.0 * s;
  if (errors.has(Kind::barLength)) p.lengths[0] *= (100.0 + s) / 100.0;
  if (errors.has(Kind::mass)) p.masses[0] *= (100.0 + 10.0 * s) / 100.0;
  return std::make_unique<PendulumChain>(p);
}

}  // namespace mbobs::models

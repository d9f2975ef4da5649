#include "nbar_chain.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "mbobs/json_reader.hpp"
#include "nbar_chain_parameters.hpp"

namespace mbobs::models {

namespace {

constexpr int kMaxLinks = 4096;

int xIndex(int i) { return 2 * i; }
int yIndex(int i) { return 2 * i + 1; }

// prefix + number (spelled out: GCC 12 warns wrongly about "x" + std::to_string(i)).
std::string indexed(const char* prefix, int number) {
  std::string out(prefix);
  out += std::to_string(number);
  return out;
}

bool usesYBranch(double angle) { return std::abs(std::sin(angle)) < 0.7; }

// One number for every element, or an array of `count` numbers.
std::vector<double> perElement(JsonReader& r, const std::string& key,
                               const std::vector<double>& fallback, int count) {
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

}  // namespace

NBarChainParameters::NBarChainParameters(int linkCount)
    : links(linkCount),
      rodLengths(static_cast<std::size_t>(std::max(linkCount, 0)), 1.0),
      rodMasses(static_cast<std::size_t>(std::max(linkCount, 0)), 1.0),
      couplerLengths(static_cast<std::size_t>(std::max(linkCount - 1, 0)), 0.5),
      couplerMasses(static_cast<std::size_t>(std::max(linkCount - 1, 0)), 0.5) {}

NBarChainParameters NBarChainParameters::fromJson(const nlohmann::json& j) {
  JsonReader r(j, "nbar-chain parameters");
  r.declare(kNBarChainParameters);
  const int links = r.integer("links", NBarChainParameters().links);
  if (links < 2 || links > kMaxLinks)
    throw InputError(r.locationOf("links") + ": expected an integer from 2 to " +
                     std::to_string(kMaxLinks) + ", got " + std::to_string(links));
  NBarChainParameters p(links);
  const auto fixed = r.numbers("fixed_point_m", {p.fixedPoint.x(), p.fixedPoint.y()}, 2);
  p.fixedPoint = {fixed[0], fixed[1]};
  p.rodLengths = perElement(r, "rod_lengths_m", p.rodLengths, links);
  requirePositive(p.rodLengths, r, "rod_lengths_m");
  p.rodMasses = perElement(r, "rod_masses_kg", p.rodMasses, links);
  requirePositive(p.rodMasses, r, "rod_masses_kg");
  p.couplerLengths = perElement(r, "coupler_lengths_m", p.couplerLengths, links - 1);
  requirePositive(p.couplerLengths, r, "coupler_lengths_m");
  p.couplerMasses = perElement(r, "coupler_masses_kg", p.couplerMasses, links - 1);
  requirePositive(p.couplerMasses, r, "coupler_masses_kg");
  p.gravity = r.number("gravity_m_s2", p.gravity);
  p.damping = r.nonNegativeNumber("crank_damping_N_m_s_rad", p.damping);
  p.constantTorque = r.number("constant_torque_N_m", p.constantTorque);
  p.initialAngle = r.number("initial_angle_rad", p.initialAngle);
  p.initialAngularVelocity = r.number("initial_angular_velocity_rad_s", p.initialAngularVelocity);
  r.finish();
  return p;
}

nlohmann::json NBarChainParameters::toJson() const {
  return {{"links", links},
          {"fixed_point_m", {fixedPoint.x(), fixedPoint.y()}},
          {"rod_lengths_m", rodLengths},
          {"rod_masses_kg", rodMasses},
          {"coupler_lengths_m", couplerLengths},
          {"coupler_masses_kg", couplerMasses},
          {"gravity_m_s2", gravity},
          {"crank_damping_N_m_s_rad", damping},
          {"constant_torque_N_m", constantTorque},
          {"initial_angle_rad", initialAngle},
          {"initial_angular_velocity_rad_s", initialAngularVelocity}};
}

NBarChain::NBarChain(NBarChainParameters parameters)
    : parameters_(std::move(parameters)), links_(parameters_.links) {
  const auto& p = parameters_;
  const auto count = static_cast<std::size_t>(std::max(links_, 0));
  if (links_ < 2 || p.rodLengths.size() != count || p.rodMasses.size() != count ||
      p.couplerLengths.size() != count - 1 || p.couplerMasses.size() != count - 1)
    throw InputError("nbar-chain: needs at least 2 links, one rod length and mass per link and one "
                     "coupler length and mass per pair of neighbouring links");
  independent_ = {2 * links_};
  setDependentIndices();
  pivots_.push_back(p.fixedPoint);
  for (int i = 1; i < links_; ++i)
    pivots_.push_back(pivots_.back() + Eigen::Vector2d(p.couplerLengths[static_cast<std::size_t>(i - 1)], 0.0));

  // Uniform slender rods (García de Jalón & Bayo 1994): m/3·I at the tip of a rod pinned to the
  // ground, and m/6·[2I I; I 2I] on the two ends of a coupler. θ carries no mass.
  std::map<std::pair<int, int>, double> mass;  // key (col, row)
  auto add = [&](int r, int c, double v) { mass[{c, r}] += v; };
  for (int i = 0; i < links_; ++i) {
    const double m = p.rodMasses[static_cast<std::size_t>(i)];
    add(xIndex(i), xIndex(i), m / 3.0);
    add(yIndex(i), yIndex(i), m / 3.0);
  }
  for (int i = 1; i < links_; ++i) {
    const double m = p.couplerMasses[static_cast<std::size_t>(i - 1)];
    for (int k : {i - 1, i}) {
      add(xIndex(k), xIndex(k), m / 3.0);
      add(yIndex(k), yIndex(k), m / 3.0);
    }
    add(xIndex(i - 1), xIndex(i), m / 6.0);
    add(xIndex(i), xIndex(i - 1), m / 6.0);
    add(yIndex(i - 1), yIndex(i), m / 6.0);
    add(yIndex(i), yIndex(i - 1), m / 6.0);
  }
  massPattern_.rows = massPattern_.cols = coordinateCount();
  massValues_.resize(static_cast<Eigen::Index>(mass.size()));
  Eigen::Index k = 0;
  for (const auto& [key, value] : mass) {
    massPattern_.add(key.second, key.first);
    massValues_[k++] = value;
  }
}

std::vector<std::string> NBarChain::coordinateNames() const {
  std::vector<std::string> names;
  for (int i = 1; i <= links_; ++i) {
    names.push_back(indexed("x", i));
    names.push_back(indexed("y", i));
  }
  names.push_back("theta");
  return names;
}

Eigen::VectorXd NBarChain::initialPositionGuess() const {
  Eigen::VectorXd q(coordinateCount());
  const double angle = parameters_.initialAngle;
  for (int i = 0; i < links_; ++i) {
    const Eigen::Vector2d tip = pivots_[static_cast<std::size_t>(i)] +
                                parameters_.rodLengths[static_cast<std::size_t>(i)] *
                                    Eigen::Vector2d(std::cos(angle), std::sin(angle));
    q[xIndex(i)] = tip.x();
    q[yIndex(i)] = tip.y();
  }
  q[2 * links_] = angle;
  return q;
}

Eigen::VectorXd NBarChain::initialIndependentVelocity() const {
  return Eigen::VectorXd::Constant(1, parameters_.initialAngularVelocity);
}

void NBarChain::massMatrix(ConstVectorRef, MatrixRef M) const {
  M.setZero();
  for (std::size_t k = 0; k < massPattern_.size(); ++k)
    M(massPattern_.row[k], massPattern_.col[k]) = massValues_[static_cast<Eigen::Index>(k)];
}

// Rows: 0 rod 1, 1 the crank-angle constraint, then for i = 1 … N − 1: 2i the coupler
// P(i−1) → Pi and 2i + 1 rod i (0-based points).
void NBarChain::constraints(ConstVectorRef q, VectorRef phi) const {
  const auto& p = parameters_;
  auto rod = [&](int i) {
    const double dx = q[xIndex(i)] - pivots_[static_cast<std::size_t>(i)].x();
    const double dy = q[yIndex(i)] - pivots_[static_cast<std::size_t>(i)].y();
    const double L = p.rodLengths[static_cast<std::size_t>(i)];
    return dx * dx + dy * dy - L * L;
  };
  const double angle = q[2 * links_], L0 = p.rodLengths[0];
  phi[0] = rod(0);
  phi[1] = usesYBranch(angle) ? q[yIndex(0)] - pivots_[0].y() - L0 * std::sin(angle)
                              : q[xIndex(0)] - pivots_[0].x() - L0 * std::cos(angle);
  for (int i = 1; i < links_; ++i) {
    const double dx = q[xIndex(i)] - q[xIndex(i - 1)], dy = q[yIndex(i)] - q[yIndex(i - 1)];
    const double d = p.couplerLengths[static_cast<std::size_t>(i - 1)];
    phi[2 * i] = dx * dx + dy * dy - d * d;
    phi[2 * i + 1] = rod(i);
  }
}

template <class Emit>
void NBarChain::forEachJacobianEntry(ConstVectorRef q, const double* v, Emit&& emit) const {
  const int theta = 2 * links_;
  const double angle = q[theta], L0 = parameters_.rodLengths[0];
  const bool yBranch = usesYBranch(angle);
  auto rod = [&](int row, int i) {
    if (v == nullptr) {
      emit(row, xIndex(i), 2.0 * (q[xIndex(i)] - pivots_[static_cast<std::size_t>(i)].x()));
      emit(row, yIndex(i), 2.0 * (q[yIndex(i)] - pivots_[static_cast<std::size_t>(i)].y()));
    } else {
      emit(row, xIndex(i), 2.0 * v[xIndex(i)]);
      emit(row, yIndex(i), 2.0 * v[yIndex(i)]);
    }
  };
  rod(0, 0);
  if (v == nullptr) {
    emit(1, xIndex(0), yBranch ? 0.0 : 1.0);
    emit(1, yIndex(0), yBranch ? 1.0 : 0.0);
    emit(1, theta, yBranch ? -L0 * std::cos(angle) : L0 * std::sin(angle));
  } else {
    emit(1, xIndex(0), 0.0);
    emit(1, yIndex(0), 0.0);
    emit(1, theta, L0 * (yBranch ? std::sin(angle) : std::cos(angle)) * v[theta]);
  }
  for (int i = 1; i < links_; ++i) {
    const double* s = v == nullptr ? q.data() : v;
    const double dx = 2.0 * (s[xIndex(i)] - s[xIndex(i - 1)]);
    const double dy = 2.0 * (s[yIndex(i)] - s[yIndex(i - 1)]);
    emit(2 * i, xIndex(i - 1), -dx);
    emit(2 * i, yIndex(i - 1), -dy);
    emit(2 * i, xIndex(i), dx);
    emit(2 * i, yIndex(i), dy);
    rod(2 * i + 1, i);
  }
}

void NBarChain::constraintJacobian(ConstVectorRef q, MatrixRef J) const {
  J.setZero();
  forEachJacobianEntry(q, nullptr, [&](int r, int c, double value) { J(r, c) = value; });
}

void NBarChain::constraintJacobianDot(ConstVectorRef q, ConstVectorRef v, MatrixRef out) const {
  out.setZero();
  forEachJacobianEntry(q, v.data(), [&](int r, int c, double value) { out(r, c) = value; });
}

void NBarChain::constraintJacobianDotTimesVelocity(ConstVectorRef q, ConstVectorRef qp,
                                                   VectorRef out) const {
  auto squared = [&](int i) { return qp[xIndex(i)] * qp[xIndex(i)] + qp[yIndex(i)] * qp[yIndex(i)]; };
  const double angle = q[2 * links_], rate = qp[2 * links_];
  out[0] = 2.0 * squared(0);
  out[1] = parameters_.rodLengths[0] * rate * rate * (usesYBranch(angle) ? std::sin(angle) : std::cos(angle));
  for (int i = 1; i < links_; ++i) {
    const double dx = qp[xIndex(i)] - qp[xIndex(i - 1)], dy = qp[yIndex(i)] - qp[yIndex(i - 1)];
    out[2 * i] = 2.0 * (dx * dx + dy * dy);
    out[2 * i + 1] = 2.0 * squared(i);
  }
}

void NBarChain::velocityTermJacobian(ConstVectorRef q, ConstVectorRef qp, MatrixRef out) const {
  out.setZero();
  const double angle = q[2 * links_], rate = qp[2 * links_];
  out(1, 2 * links_) = parameters_.rodLengths[0] * rate * rate *
                       (usesYBranch(angle) ? std::cos(angle) : -std::sin(angle));
}

void NBarChain::forces(ConstVectorRef, ConstVectorRef qp, double, VectorRef Q) const {
  const auto& p = parameters_;
  Q.setZero();
  for (int i = 0; i < links_; ++i) Q[yIndex(i)] += 0.5 * p.gravity * p.rodMasses[static_cast<std::size_t>(i)];
  for (int i = 1; i < links_; ++i) {
    const double halfWeight = 0.5 * p.gravity * p.couplerMasses[static_cast<std::size_t>(i - 1)];
    Q[yIndex(i - 1)] += halfWeight;
    Q[yIndex(i)] += halfWeight;
  }
  Q[2 * links_] = -p.damping * qp[2 * links_] + p.constantTorque;
}

void NBarChain::forceJacobians(ConstVectorRef, ConstVectorRef, double, MatrixRef K, MatrixRef C) const {
  K.setZero();
  C.setZero();
  C(2 * links_, 2 * links_) = parameters_.damping;
}

double NBarChain::potentialEnergy(ConstVectorRef q) const {
  const auto& p = parameters_;
  double V = 0.0;
  for (int i = 0; i < links_; ++i)
    V -= 0.5 * p.gravity * p.rodMasses[static_cast<std::size_t>(i)] *
         (pivots_[static_cast<std::size_t>(i)].y() + q[yIndex(i)]);
  for (int i = 1; i < links_; ++i)
    V -= 0.5 * p.gravity * p.couplerMasses[static_cast<std::size_t>(i - 1)] * (q[yIndex(i - 1)] + q[yIndex(i)]);
  return V;
}

std::vector<PlanarBody> NBarChain::planarBodies() const {
  std::vector<PlanarBody> bodies;
  for (int i = 0; i < links_; ++i)
    bodies.push_back({indexed("link", i + 1),
                      PlanarPoint{true, -1, -1, pivots_[static_cast<std::size_t>(i)]},
                      PlanarPoint{false, xIndex(i), yIndex(i), Eigen::Vector2d::Zero()},
                      i == 0 ? 2 * links_ : -1});
  for (int i = 1; i < links_; ++i)
    bodies.push_back({indexed("coupler", i),
                      PlanarPoint{false, xIndex(i - 1), yIndex(i - 1), Eigen::Vector2d::Zero()},
                      PlanarPoint{false, xIndex(i), yIndex(i), Eigen::Vector2d::Zero()}, -1});
  return bodies;
}

SparsityPattern NBarChain::constraintJacobianPattern() const {
  SparsityPattern pattern;
  pattern.rows = constraintCount();
  pattern.cols = coordinateCount();
  forEachJacobianEntry(initialPositionGuess(), nullptr, [&](int r, int c, double) { pattern.add(r, c); });
  return pattern;
}

SparsityPattern NBarChain::forceJacobianPattern() const {
  SparsityPattern pattern;
  pattern.rows = pattern.cols = coordinateCount();
  pattern.add(2 * links_, 2 * links_);
  return pattern;
}

void NBarChain::constraintJacobianValues(ConstVectorRef q, VectorRef values) const {
  Eigen::Index k = 0;
  forEachJacobianEntry(q, nullptr, [&](int, int, double value) { values[k++] = value; });
}

void NBarChain::constraintJacobianDotValues(ConstVectorRef q, ConstVectorRef v, VectorRef values) const {
  Eigen::Index k = 0;
  forEachJacobianEntry(q, v.data(), [&](int, int, double value) { values[k++] = value; });
}

void NBarChain::massMatrixValues(ConstVectorRef, VectorRef values) const { values = massValues_; }

void NBarChain::forceJacobianValues(ConstVectorRef, ConstVectorRef, double, VectorRef kValues,
                                    VectorRef cValues) const {
  kValues[0] = 0.0;
  cValues[0] = parameters_.damping;
}

std::unique_ptr<Model> NBarChain::withErrors(const ModelErrors& errors) const {
  using Kind = ModelErrors::Kind;
  NBarChainParameters p = parameters_;
  const double s = errors.scale;
  if (errors.has(Kind::gravity)) p.gravity += 1.0 * s;
  if (errors.has(Kind::initialPosition)) p.initialAngle += s * std::numbers::pi / 16.0;
  if (errors.has(Kind::initialVelocity)) p.initialAngularVelocity += 10.0 * s;
  if (errors.has(Kind::dampingRemoved)) p.damping -= s * p.damping;
  if (errors.has(Kind::dampingAdded)) p.damping += 10.0 * s;
  if (errors.has(Kind::barLength)) p.rodLengths[0] *= (100.0 + s) / 100.0;
  if (errors.has(Kind::mass)) p.rodMasses[0] *= (100.0 + 10.0 * s) / 100.0;
  if (errors.has(Kind::constantTorque)) p.constantTorque = 0.0;
  return std::make_unique<NBarChain>(p);
}

}  // namespace mbobs::models

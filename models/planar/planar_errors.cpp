// The study's model errors (ModelErrors) on a file-described mechanism: the same arithmetic as
// the hand-written linkages (models/fourbar, models/fivebar), applied to the elements the file's
// model_errors names.
#include <numbers>

#include "planar_model.hpp"

namespace mbobs::models::planar {
namespace {

bool hasDamping(const Mechanism& m) { return !m.springs.empty() || !m.coordinateSprings.empty(); }

template <class Change>
void forEachDamping(Mechanism& m, Change&& change) {
  for (auto& s : m.springs) change(s.damping);
  for (auto& s : m.coordinateSprings) change(s.damping);
}

}  // namespace

std::unique_ptr<Model> PlanarModel::withErrors(const ModelErrors& errors) const {
  using Kind = ModelErrors::Kind;
  Mechanism m = mechanism_;
  for (const Kind kind : {Kind::dampingRemoved, Kind::dampingAdded})
    if (errors.has(kind) && !hasDamping(m))
      throw InputError("model '" + name() + "' (" + m.file + ") has no damping, so the model error '" +
                       ModelErrors::name(kind) + "' cannot be applied to it; add a spring or coordinate spring "
                       "(damping 0) to the mechanism file for it to act on");
  if (errors.has(Kind::barLength) && m.redundantConstraints > 0)
    throw InputError("model '" + name() + "' (" + m.file + ") has redundant constraints, which one body's "
                     "length error would make contradict each other (the mechanism would lock), so the model "
                     "error 'bar_length' cannot be applied to it; expected gravity, initial_position, "
                     "initial_velocity, damping_removed, damping_added, mass or constant_torque");
  const double s = errors.scale;
  if (errors.has(Kind::gravity)) m.gravity += 1.0 * s;
  const Eigen::VectorXd q0 = m.initialGuess(), v0 = m.initialVelocities();
  for (int q : m.independent) {
    if (errors.has(Kind::initialPosition)) m.setInitial(q, q0[q] + s * std::numbers::pi / 16.0);
    if (errors.has(Kind::initialVelocity)) m.setInitialVelocity(q, v0[q] + 10.0 * s);
  }
  if (errors.has(Kind::dampingRemoved)) forEachDamping(m, [&](double& c) { c -= s * c; });
  if (errors.has(Kind::dampingAdded)) forEachDamping(m, [&](double& c) { c += 10.0 * s; });
  if (errors.has(Kind::barLength)) {
    // The body keeps its shape and its mass properties (a uniform bar stays uniform).
    auto& b = m.bodies[static_cast<std::size_t>(m.barLengthBody)];
    const double factor = (100.0 + s) / 100.0;
    for (auto& p : b.local) p *= factor;
    if (b.uniformBar) b.centreOfMass = {0.5 * b.length(), 0.0}, b.inertia = b.mass * b.length() * b.length() / 12.0;
  }
  if (errors.has(Kind::mass)) {
    auto& b = m.bodies[static_cast<std::size_t>(m.massBody)];
    const double factor = (100.0 + 10.0 * s) / 100.0;
    b.mass *= factor;
    b.inertia *= factor;
  }
  if (errors.has(Kind::constantTorque))
    for (auto& t : m.torques) t.constant = 0.0;
  return std::make_unique<PlanarModel>(std::move(m));
}

std::unique_ptr<PlanarModel> loadPlanarModel(const std::string& path) {
  return std::make_unique<PlanarModel>(readMechanismFile(path));
}

}  // namespace mbobs::models::planar

// The resolved description as JSON in the mechanism-file format (Model::parameters()): names for
// indices, body geometry in the body frame, every default written out.
#include "mechanism.hpp"

namespace mbobs::models::planar {
namespace {
nlohmann::json pair(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }

nlohmann::json table(const TimeTable& t, const std::string& key) {
  return {{"time_s", t.t}, {key, t.values}};
}
}  // namespace

nlohmann::json Mechanism::toJson() const {
  const auto names = coordinateNames();
  const auto pointName = [&](int p) { return points[static_cast<std::size_t>(p)].name; };
  const auto isAngle = [&](int q) {
    const int c = q - (coordinateCount() - static_cast<int>(coordinates.size()));
    return c >= 0 && coordinates[static_cast<std::size_t>(c)].kind != Coordinate::Kind::distance;
  };
  nlohmann::json j = {{"name", name}, {"tuning", tuning}, {"gravity_m_s2", gravity}};
  if (redundantConstraints > 0) j["redundant_constraints"] = redundantConstraints;
  for (const auto& p : points) {
    nlohmann::json e = {{"name", p.name}, {p.fixed ? "fixed_m" : "guess_m", pair(p.position)}};
    if (!p.fixed) e["initial_velocity_m_s"] = pair(p.velocity);
    j["points"].push_back(e);
  }
  for (const auto& b : bodies) {
    nlohmann::json e = {{"name", b.name}, {"mass_kg", b.mass}};
    for (int p : b.points) e["points"].push_back(pointName(p));
    for (const auto& l : b.local) e["geometry_m"].push_back(pair(l));
    if (b.uniformBar) e["uniform_bar"] = true;
    else e.update({{"centre_of_mass_m", pair(b.centreOfMass)}, {"inertia_kg_m2", b.inertia}});
    j["bodies"].push_back(e);
  }
  for (const auto& s : sliders) {
    nlohmann::json e = {{"name", s.name}, {"line", {pointName(s.lineFrom), pointName(s.lineTo)}}};
    if (s.slidingBody >= 0) e["body"] = bodies[static_cast<std::size_t>(s.slidingBody)].name;
    else e["point"] = pointName(s.point);
    j[s.slidingBody >= 0 ? "prismatic_joints" : "sliders"].push_back(e);
  }
  static const char* const types[] = {"angle", "relative_angle", "distance"};
  for (const auto& c : coordinates) {
    const bool angle = c.kind != Coordinate::Kind::distance;
    nlohmann::json e = {{"name", c.name}, {"type", types[static_cast<int>(c.kind)]},
                        {"points", {pointName(c.from), pointName(c.to)}},
                        {angle ? "initial_rad" : "initial_m", c.initial},
                        {angle ? "initial_velocity_rad_s" : "initial_velocity_m_s", c.initialVelocity}};
    if (c.kind == Coordinate::Kind::relativeAngle) e["reference"] = {pointName(c.from1), pointName(c.to1)};
    j["coordinates"].push_back(e);
  }
  for (int q : independent) j["independent"].push_back(names[static_cast<std::size_t>(q)]);
  nlohmann::json forces = nlohmann::json::object();
  for (const auto& s : springs)
    forces["springs"].push_back({{"name", s.name}, {"points", {pointName(s.from), pointName(s.to)}},
                                 {"stiffness_N_m", s.stiffness}, {"free_length_m", s.freeLength},
                                 {"damping_N_s_m", s.damping}});
  for (const auto& s : coordinateSprings) {
    const bool angle = isAngle(s.coordinate);
    forces["coordinate_springs"].push_back(
        {{"name", s.name}, {"coordinate", names[static_cast<std::size_t>(s.coordinate)]},
         {angle ? "stiffness_N_m_rad" : "stiffness_N_m", s.stiffness}, {angle ? "rest_rad" : "rest_m", s.rest},
         {angle ? "damping_N_m_s_rad" : "damping_N_s_m", s.damping}});
  }
  for (const auto& t : torques) {
    const std::string key = isAngle(t.coordinate) ? "torque_N_m" : "force_N";
    nlohmann::json e = {{"name", t.name}, {"coordinate", names[static_cast<std::size_t>(t.coordinate)]}};
    if (t.table.empty()) e[key] = t.constant;
    else e.update(table(t.table, key));
    forces["torques"].push_back(e);
  }
  j["forces"] = forces;
  for (const auto& d : drivers) {
    nlohmann::json e = {{"name", d.name}, {"coordinate", names[static_cast<std::size_t>(d.coordinate)]}};
    e.update(table(d.table, isAngle(d.coordinate) ? "value_rad" : "value_m"));
    j["driving_constraints"].push_back(e);
  }
  j["model_errors"] = {{"bar_length", bodies[static_cast<std::size_t>(barLengthBody)].name},
                       {"mass", bodies[static_cast<std::size_t>(massBody)].name}};
  return j;
}

}  // namespace mbobs::models::planar

// Reading a mechanism file: every key checked for type and range, every name resolved, with
// the file and JSON path in each message (docs/mechanism-format.md is the format).
#include <cmath>
#include <filesystem>
#include <map>

#include "mbobs/json_reader.hpp"
#include "mbobs/json_text.hpp"
#include "mbobs/text.hpp"
#include "mechanism.hpp"

namespace mbobs::models::planar {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "(none)" : out;
}

/// Names of one kind of element, each given once, looked up with a helpful message.
class NameTable {
public:
  explicit NameTable(std::string what) : what_(std::move(what)) {}
  void add(const std::string& name, int index, const std::string& location) {
    if (name.empty()) throw InputError(location + ": a " + what_ + " name must not be empty");
    if (!index_.emplace(name, index).second)
      throw InputError(location + ": duplicate " + what_ + " name '" + name + "'");
    names_.push_back(name);
  }
  int find(const std::string& name, const std::string& location) const {
    const auto it = index_.find(name);
    if (it != index_.end()) return it->second;
    const std::string near = JsonReader::nearest(name, names_);
    throw InputError(location + ": unknown " + what_ + " '" + name + "'; " + what_ + "s: " +
                     joined(names_) + (near.empty() ? "" : "; did you mean '" + near + "'?"));
  }

private:
  std::string what_;
  std::map<std::string, int> index_;
  std::vector<std::string> names_;
};

/// The array at `key` (empty if absent), each element given to `each(reader, index)`.
template <class Each>
void forEachObject(JsonReader& r, const std::string& key, Each&& each) {
  if (!r.has(key)) return;
  const auto& array = r.value(key);
  if (!array.is_array()) throw InputError(r.locationOf(key) + ": expected an array of objects");
  for (std::size_t i = 0; i < array.size(); ++i) {
    JsonReader element(array[i], r.locationOf(key) + "/" + std::to_string(i));
    element.string("note", "");  // free text, as in experiment files
    each(element, static_cast<int>(i));
    element.finish();
  }
}

std::vector<std::string> strings(JsonReader& r, const std::string& key, std::size_t minimum,
                                 std::size_t maximum) {
  const auto& v = r.value(key);
  const std::string expected = minimum == maximum ? std::to_string(minimum)
                                                  : std::to_string(minimum) + " or more";
  if (!v.is_array() || v.size() < minimum || v.size() > maximum)
    throw InputError(r.locationOf(key) + ": expected an array of " + expected + " names");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_string())
      throw InputError(r.locationOf(key) + "/" + std::to_string(i) + ": expected a name (string)");
    out.push_back(v[i].get<std::string>());
  }
  return out;
}

Eigen::Vector2d vector2(JsonReader& r, const std::string& key) {
  const auto v = r.numbers(key, {}, 2);
  return {v[0], v[1]};
}

TimeTable readTable(JsonReader& r, const std::string& valueKey) {
  TimeTable table;
  table.t = r.numbers("time_s", {});
  table.values = r.numbers(valueKey, {});
  if (table.t.empty() || table.t.size() != table.values.size())
    throw InputError(r.locationOf(valueKey) + ": expected as many values as times in time_s (" +
                     std::to_string(table.t.size()) + "), and at least one");
  for (std::size_t i = 1; i < table.t.size(); ++i)
    if (!(table.t[i] > table.t[i - 1]))
      throw InputError(r.locationOf("time_s") + "/" + std::to_string(i) +
                       ": expected strictly increasing times");
  return table;
}

/// Reads the file's parts in order, each name checked against what was read before it.
class Reader {
public:
  Reader(const nlohmann::json& j, const std::string& file)
      : root_(j, file + ": "), file_(file) {
    m_.file = file;
  }

  Mechanism read() {
    root_.string("note", "");
    m_.name = root_.string("name", std::filesystem::path(file_).stem().string());
    m_.tuning = root_.string("tuning", m_.name);
    m_.gravity = root_.number("gravity_m_s2", m_.gravity);
    m_.redundantConstraints = root_.integer("redundant_constraints", 0);
    if (m_.redundantConstraints < 0)
      throw InputError(root_.locationOf("redundant_constraints") + ": expected a count of redundant constraints (0 or more), got " +
                       std::to_string(m_.redundantConstraints));
    readPoints();
    readBodies();
    forEachObject(root_, "sliders", [&](JsonReader& r, int) { readSlider(r, false); });
    forEachObject(root_, "prismatic_joints", [&](JsonReader& r, int) { readSlider(r, true); });
    readCoordinates();
    readIndependent();
    readForces();
    readDrivers();
    readModelErrors();
    try {
      root_.finish();
    } catch (const InputError& e) {  // the root's JSON path is empty: "FILE: unknown key ..."
      std::string message = e.what();
      const std::string file = escapeControlBytes(file_);  // as the message shows it
      if (message.rfind(file + ": : ", 0) == 0) message.erase(file.size(), 2);
      throw InputError(message);
    }
    checkEveryPointOnABody();
    return m_;
  }

private:
  int point(JsonReader& r, const std::string& key) {
    return points_.find(r.string(key, ""), r.locationOf(key));
  }
  /// Distinct point names (a segment, a line, a body's points).
  std::vector<int> pointList(JsonReader& r, const std::string& key, std::size_t minimum,
                             std::size_t maximum) {
    std::vector<int> out;
    const auto names = strings(r, key, minimum, maximum);
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string where = r.locationOf(key) + "/" + std::to_string(i);
      out.push_back(points_.find(names[i], where));
      for (std::size_t j = 0; j < i; ++j)
        if (out[j] == out[i]) throw InputError(where + ": point '" + names[i] + "' named twice");
    }
    return out;
  }
  int coordinate(JsonReader& r, const std::string& key) {
    if (!r.has(key)) throw InputError(r.locationOf(key) + ": missing required key (a coordinate name)");
    return coordinates_.find(r.string(key, ""), r.locationOf(key));
  }
  bool isAngle(int q) const {
    const int c = q - 2 * movingPoints_;
    return c >= 0 && m_.coordinates[static_cast<std::size_t>(c)].kind != Coordinate::Kind::distance;
  }
  /// The force element's name (default "<kind>/<index>"), checked unique among forces.
  std::string forceName(JsonReader& r, const std::string& kind, int index) {
    const std::string name = r.string("name", kind + "/" + std::to_string(index));
    forces_.add(name, static_cast<int>(forceCount_++), r.locationOf("name"));
    return name;
  }

  void readPoints() {
    forEachObject(root_, "points", [&](JsonReader& r, int i) {
      Point p;
      p.name = r.string("name", "");
      points_.add(p.name, i, r.locationOf("name"));
      if (r.has("fixed_m") == r.has("guess_m"))
        throw InputError(r.locationOf("fixed_m") + ": point '" + p.name +
                         "' needs exactly one of fixed_m (a ground point) and guess_m (a moving point)");
      p.fixed = r.has("fixed_m");
      p.position = vector2(r, p.fixed ? "fixed_m" : "guess_m");
      if (!p.fixed) {
        coordinates_.add("x" + p.name, 2 * movingPoints_, r.locationOf("name"));
        coordinates_.add("y" + p.name, 2 * movingPoints_ + 1, r.locationOf("name"));
        ++movingPoints_;
        if (r.has("initial_velocity_m_s")) p.velocity = vector2(r, "initial_velocity_m_s");
      }
      m_.points.push_back(p);
    });
    if (movingPoints_ == 0) throw InputError(root_.locationOf("points") + ": expected at least one moving point (guess_m)");
  }
  void readBodies() {
    forEachObject(root_, "bodies", [&](JsonReader& r, int i) {
      Body b;
      b.name = r.string("name", "");
      bodies_.add(b.name, i, r.locationOf("name"));
      b.points = pointList(r, "points", 2, 64);
      bool moving = false;
      for (int p : b.points) moving = moving || !m_.points[static_cast<std::size_t>(p)].fixed;
      if (!moving)
        throw InputError(r.locationOf("points") + ": body '" + b.name +
                         "' is on fixed points only (the ground is implied: leave it out)");
      readGeometry(r, b);
      b.mass = r.nonNegativeNumber("mass_kg", 0.0);
      b.uniformBar = r.boolean("uniform_bar", false);
      if (b.uniformBar) {
        b.centreOfMass = {0.5 * b.length(), 0.0};
        b.inertia = b.mass * b.length() * b.length() / 12.0;
      } else {
        const Eigen::Vector2d c = r.has("centre_of_mass_m") ? vector2(r, "centre_of_mass_m")
                                                            : Eigen::Vector2d(geometry_[0]);
        b.centreOfMass = toBodyFrame(c);
        b.inertia = r.nonNegativeNumber("inertia_kg_m2", 0.0);
      }
      m_.bodies.push_back(b);
    });
    if (m_.bodies.empty()) throw InputError(root_.locationOf("bodies") + ": expected at least one body");
  }

  /// The points in the body frame, from length_m (two points), geometry_m (any frame fixed
  /// to the body, e.g. a drawing's), or else the points' positions in the file.
  void readGeometry(JsonReader& r, Body& b) {
    const std::size_t k = b.points.size();
    geometry_.clear();
    if (r.has("length_m")) {
      if (k != 2) throw InputError(r.locationOf("length_m") + ": only for a body on two points; give geometry_m");
      geometry_ = {{0.0, 0.0}, {r.positiveNumber("length_m", 1.0), 0.0}};
    } else if (r.has("geometry_m")) {
      const auto& g = r.value("geometry_m");
      if (!g.is_array() || g.size() != k)
        throw InputError(r.locationOf("geometry_m") + ": expected one [x, y] per point (" + std::to_string(k) + ")");
      for (std::size_t i = 0; i < k; ++i) {
        const std::string where = r.locationOf("geometry_m") + "/" + std::to_string(i);
        if (!g[i].is_array() || g[i].size() != 2 || !g[i][0].is_number() || !g[i][1].is_number() ||
            !std::isfinite(g[i][0].get<double>()) || !std::isfinite(g[i][1].get<double>()))
          throw InputError(where + ": expected [x, y] (m), got " + g[i].dump());
        geometry_.emplace_back(g[i][0].get<double>(), g[i][1].get<double>());
      }
    } else {
      for (int p : b.points) geometry_.push_back(m_.points[static_cast<std::size_t>(p)].position);
    }
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t j = 0; j < i; ++j) {
        const double scale = std::max(1.0, geometry_[i].norm() + geometry_[j].norm());
        if ((geometry_[i] - geometry_[j]).norm() <= 1e-9 * scale)
          throw InputError(r.locationOf("points") + ": body '" + b.name + "' is on coincident points '" +
                           m_.points[static_cast<std::size_t>(b.points[j])].name + "' and '" +
                           m_.points[static_cast<std::size_t>(b.points[i])].name + "'");
      }
    const double L = (geometry_[1] - geometry_[0]).norm();
    if (!(std::isfinite(L) && L > 0.0))
      throw InputError(r.locationOf("points") + ": body '" + b.name +
                       "': expected a finite, non-zero distance between its first two points");
    for (const auto& g : geometry_) b.local.push_back(toBodyFrame(g));
    b.local[0].setZero();
    if (r.has("length_m")) b.local[1] = geometry_[1];  // exactly (L, 0)
    else b.local[1].y() = 0.0;
  }
  Eigen::Vector2d toBodyFrame(const Eigen::Vector2d& g) const {
    const Eigen::Vector2d u = geometry_[1] - geometry_[0];
    const Eigen::Vector2d e = u / u.norm(), d = g - geometry_[0];
    return {e.dot(d), e.x() * d.y() - e.y() * d.x()};
  }

  void readSlider(JsonReader& r, bool prismatic) {
    Slider s;
    s.name = r.string("name", "");
    sliders_.add(s.name, static_cast<int>(m_.sliders.size()), r.locationOf("name"));
    const auto line = pointList(r, "line", 2, 2);
    s.lineFrom = line[0];
    s.lineTo = line[1];
    const bool ground = m_.points[static_cast<std::size_t>(s.lineFrom)].fixed &&
                        m_.points[static_cast<std::size_t>(s.lineTo)].fixed;
    if (!ground && m_.bodyWith(s.lineFrom, s.lineTo) < 0)
      throw InputError(r.locationOf("line") + ": slider '" + s.name +
                       "': the line's two points are neither fixed nor on one body");
    if (prismatic) {
      s.slidingBody = bodies_.find(r.string("body", ""), r.locationOf("body"));
      s.point = m_.bodies[static_cast<std::size_t>(s.slidingBody)].points[0];
    } else {
      s.point = point(r, "point");
    }
    if (s.point == s.lineFrom || s.point == s.lineTo)
      throw InputError(r.locationOf(prismatic ? "body" : "point") + ": " + (prismatic ? "prismatic joint '" : "slider '") +
                       s.name + "': the sliding point '" + m_.points[static_cast<std::size_t>(s.point)].name +
                       "' is one of the line's points");
    m_.sliders.push_back(s);
  }

  void readCoordinates() {
    forEachObject(root_, "coordinates", [&](JsonReader& r, int i) {
      Coordinate c;
      c.name = r.string("name", "");
      coordinates_.add(c.name, 2 * movingPoints_ + i, r.locationOf("name"));
      const std::string type = r.string("type", "");
      if (type == "angle") c.kind = Coordinate::Kind::absoluteAngle;
      else if (type == "relative_angle") c.kind = Coordinate::Kind::relativeAngle;
      else if (type == "distance") c.kind = Coordinate::Kind::distance;
      else throw InputError(r.locationOf("type") + ": coordinate '" + c.name +
                            "': expected \"angle\", \"relative_angle\" or \"distance\", got '" + type + "'");
      const auto p = pointList(r, "points", 2, 2);
      c.from = p[0];
      c.to = p[1];
      const bool angle = c.kind != Coordinate::Kind::distance;
      if (angle) requireOneBody(r, "points", c.name, c.from, c.to);
      if (c.kind == Coordinate::Kind::relativeAngle) {
        const auto ref = pointList(r, "reference", 2, 2);
        c.from1 = ref[0];
        c.to1 = ref[1];
        requireOneBody(r, "reference", c.name, c.from1, c.to1);
      }
      c.initial = r.number(angle ? "initial_rad" : "initial_m", 0.0);
      c.initialVelocity = r.number(angle ? "initial_velocity_rad_s" : "initial_velocity_m_s", 0.0);
      m_.coordinates.push_back(c);
    });
  }
  void requireOneBody(JsonReader& r, const std::string& key, const std::string& name, int a, int b) {
    if (m_.bodyWith(a, b) < 0)
      throw InputError(r.locationOf(key) + ": angle coordinate '" + name + "': points '" +
                       m_.points[static_cast<std::size_t>(a)].name + "' and '" +
                       m_.points[static_cast<std::size_t>(b)].name + "' are not on one body");
  }

  void readIndependent() {
    if (!root_.has("independent"))
      throw InputError(root_.locationOf("independent") + ": missing required key (the names of the independent coordinates)");
    const auto names = strings(root_, "independent", 1, 1024);
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string where = root_.locationOf("independent") + "/" + std::to_string(i);
      const int q = coordinates_.find(names[i], where);
      for (int other : m_.independent)
        if (other == q) throw InputError(where + ": coordinate '" + names[i] + "' named twice");
      m_.independent.push_back(q);
    }
  }

  void readForces() {
    if (!root_.has("forces")) return;
    JsonReader f(root_.value("forces"), root_.locationOf("forces"));
    forEachObject(f, "springs", [&](JsonReader& r, int i) {
      Spring s;
      s.name = forceName(r, "springs", i);
      const auto p = pointList(r, "points", 2, 2);
      s.from = p[0];
      s.to = p[1];
      s.stiffness = r.nonNegativeNumber("stiffness_N_m", 0.0);
      s.freeLength = r.nonNegativeNumber("free_length_m", 0.0);
      s.damping = r.nonNegativeNumber("damping_N_s_m", 0.0);
      m_.springs.push_back(s);
    });
    forEachObject(f, "coordinate_springs", [&](JsonReader& r, int i) {
      CoordinateSpring s;
      s.name = forceName(r, "coordinate_springs", i);
      s.coordinate = coordinate(r, "coordinate");
      const bool angle = isAngle(s.coordinate);
      s.stiffness = r.nonNegativeNumber(angle ? "stiffness_N_m_rad" : "stiffness_N_m", 0.0);
      s.rest = r.number(angle ? "rest_rad" : "rest_m", 0.0);
      s.damping = r.nonNegativeNumber(angle ? "damping_N_m_s_rad" : "damping_N_s_m", 0.0);
      m_.coordinateSprings.push_back(s);
    });
    forEachObject(f, "torques", [&](JsonReader& r, int i) {
      Torque t;
      t.name = forceName(r, "torques", i);
      t.coordinate = coordinate(r, "coordinate");
      const std::string key = isAngle(t.coordinate) ? "torque_N_m" : "force_N";
      if (r.has("time_s")) t.table = readTable(r, key);
      else t.constant = r.number(key, 0.0);
      m_.torques.push_back(t);
    });
    f.finish();
  }

  void readDrivers() {
    forEachObject(root_, "driving_constraints", [&](JsonReader& r, int i) {
      Driver d;
      d.name = r.string("name", "driving_constraints/" + std::to_string(i));
      d.coordinate = coordinate(r, "coordinate");
      for (int q : m_.independent)
        if (q == d.coordinate)
          throw InputError(r.locationOf("coordinate") + ": driving constraint '" + d.name +
                           "' drives an independent coordinate; drive a dependent one");
      d.table = readTable(r, isAngle(d.coordinate) ? "value_rad" : "value_m");
      m_.drivers.push_back(d);
    });
  }

  void readModelErrors() {
    m_.barLengthBody = m_.massBody = 0;
    if (!root_.has("model_errors")) return;
    JsonReader r(root_.value("model_errors"), root_.locationOf("model_errors"));
    if (r.has("bar_length")) m_.barLengthBody = bodies_.find(r.string("bar_length", ""), r.locationOf("bar_length"));
    if (r.has("mass")) m_.massBody = bodies_.find(r.string("mass", ""), r.locationOf("mass"));
    r.finish();
  }

  void checkEveryPointOnABody() const {
    std::vector<bool> onABody(m_.points.size(), false);
    for (const auto& b : m_.bodies)
      for (int q : b.points) onABody[static_cast<std::size_t>(q)] = true;
    for (std::size_t p = 0; p < m_.points.size(); ++p)
      if (!m_.points[p].fixed && !onABody[p])
        throw InputError(root_.locationOf("points") + ": point '" + m_.points[p].name + "' is on no body");
  }

  JsonReader root_;
  std::string file_;
  Mechanism m_;
  NameTable points_{"point"}, bodies_{"body"}, coordinates_{"coordinate"}, sliders_{"slider"},
      forces_{"force"};
  int movingPoints_ = 0;
  std::size_t forceCount_ = 0;
  std::vector<Eigen::Vector2d> geometry_;
};

}  // namespace

Mechanism readMechanism(const nlohmann::json& j, const std::string& file) {
  if (!j.is_object()) throw InputError(file + ": expected a JSON object (a mechanism, docs/mechanism-format.md)");
  Reader reader(j, file);
  return reader.read();
}

Mechanism readMechanismFile(const std::string& path) { return readMechanism(readStrictJsonFile(path), path); }

}  // namespace mbobs::models::planar

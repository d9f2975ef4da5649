#pragma once
/// A planar mechanism as a mechanism file describes it (docs/mechanism-format.md): points,
/// rigid bodies on them, sliders, extra coordinates (angles, distances), forces and driving
/// constraints, every element by name. Names are resolved to indices here (readMechanism);
/// PlanarAssembly turns the description into the flat arrays the model evaluates.
/// Units are SI: m, kg, kg·m², rad, N, N·m, s.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace mbobs::models::planar {

/// A piecewise-linear function of time: the end values are held outside [t.front(), t.back()].
struct TimeTable {
  std::vector<double> t;       ///< s, strictly increasing
  std::vector<double> values;  ///< one per time
  bool empty() const { return t.empty(); }
  /// Value and slope at time `time` (slope 0 outside the table).
  void at(double time, double& value, double& slope) const;
};

struct Point {
  std::string name;
  bool fixed = false;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< m: fixed position or initial guess
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  ///< m/s, used if x or y is independent
};

/// A rigid body on two or more points. Body frame: origin at the first point, x axis towards
/// the second; local[i] is point i in that frame (local[0] = 0, local[1] = (L, 0)).
struct Body {
  std::string name;
  std::vector<int> points;             ///< indices into Mechanism::points
  std::vector<Eigen::Vector2d> local;  ///< m, one per point
  bool uniformBar = false;             ///< mass spread evenly along first → second point
  double mass = 0.0;                   ///< kg
  Eigen::Vector2d centreOfMass = Eigen::Vector2d::Zero();  ///< m, body frame
  double inertia = 0.0;                ///< kg·m² about the centre of mass
  double length() const { return local[1].x(); }
};

/// A point kept on the line through two points of one body or of the ground; `parallel`
/// adds that the sliding body's first two points stay parallel to that line (a prismatic
/// joint), with `point` the sliding body's first point.
struct Slider {
  std::string name;
  int point = -1;
  int lineFrom = -1, lineTo = -1;
  int slidingBody = -1;  ///< prismatic joints only, else −1
};

/// A coordinate beyond the points' x, y: an absolute angle (of from → to against +x), a
/// relative angle (of vector 2 against vector 1), or a distance (|to − from|).
struct Coordinate {
  enum class Kind { absoluteAngle, relativeAngle, distance };
  std::string name;
  Kind kind = Kind::absoluteAngle;
  int from = -1, to = -1;      ///< points of the (second, for relative) vector
  int from1 = -1, to1 = -1;    ///< relative angles: the points of the first vector
  double initial = 0.0;        ///< rad or m: value, or starting guess if dependent
  double initialVelocity = 0.0;  ///< rad/s or m/s, used when independent
};

/// A linear spring-damper between two points (force along the line joining them).
struct Spring {
  std::string name;
  int from = -1, to = -1;
  double stiffness = 0.0;   ///< N/m
  double freeLength = 0.0;  ///< m
  double damping = 0.0;     ///< N·s/m
};

/// A torsional (or, on a distance, linear) spring-damper acting on one coordinate of q.
struct CoordinateSpring {
  std::string name;
  int coordinate = -1;      ///< index in q
  double stiffness = 0.0;   ///< N·m/rad (N/m on a distance)
  double rest = 0.0;        ///< rad (m)
  double damping = 0.0;     ///< N·m·s/rad (N·s/m)
};

/// A generalized force on one coordinate of q: constant, or a time table.
struct Torque {
  std::string name;
  int coordinate = -1;  ///< index in q
  double constant = 0.0;  ///< N·m (N on a distance)
  TimeTable table;        ///< if not empty, replaces `constant`
};

/// A driving constraint q_k − b(t) = 0 on one coordinate of q.
struct Driver {
  std::string name;
  int coordinate = -1;  ///< index in q
  TimeTable table;      ///< b(t): rad or m
};

struct Mechanism {
  std::string file;    ///< where it was read from ("" if built in code)
  std::string name;    ///< the mechanism's own name
  std::string tuning;  ///< what the model reports as its name()
  double gravity = -9.81;  ///< m/s², signed along +y
  std::vector<Point> points;
  std::vector<Body> bodies;
  std::vector<Slider> sliders;
  std::vector<Coordinate> coordinates;
  std::vector<int> independent;  ///< indices in q
  std::vector<Spring> springs;
  std::vector<CoordinateSpring> coordinateSprings;
  std::vector<Torque> torques;
  std::vector<Driver> drivers;
  /// Declared redundant constraint rows: rows of Φq beyond its rank (a double parallelogram's
  /// third rod); checked against the rank at the initial guess.
  int redundantConstraints = 0;
  int barLengthBody = 0;  ///< the body the bar_length model error scales
  int massBody = 0;       ///< the body the mass model error scales

  /// Index in q of moving point p's x (its y follows), or −1 for a fixed point.
  int pointCoordinate(int point) const;
  /// Index in q of Mechanism::coordinates[c].
  int extraCoordinate(int c) const;
  /// Number of coordinates n and their names, in q order ("x<point>", "y<point>", then the
  /// coordinates in file order).
  int coordinateCount() const;
  std::vector<std::string> coordinateNames() const;
  /// The body holding both points, or −1.
  int bodyWith(int a, int b) const;
  /// The distance between two points of body `b` (m).
  double distanceOn(int body, int a, int b) const;
  /// The points' initial guesses and the coordinates' initial values, in q order.
  Eigen::VectorXd initialGuess() const;
  /// Initial velocities in q order (points' initial_velocity_m_s, coordinates'
  /// initial velocities); the model keeps the independent entries.
  Eigen::VectorXd initialVelocities() const;
  /// Sets the initial value (guess) of coordinate q, in q order.
  void setInitial(int q, double value);
  void setInitialVelocity(int q, double value);

  /// The description as a mechanism file would give it (resolved values, names for indices).
  nlohmann::json toJson() const;
};

/// Reads a mechanism from parsed JSON; `file` starts every message ("FILE: /bodies/2/points:
/// unknown point 'C'; points: A, B, 1"). Throws InputError for any structural error.
Mechanism readMechanism(const nlohmann::json& j, const std::string& file);
/// Reads the file at `path` with the strict JSON reader, then readMechanism.
Mechanism readMechanismFile(const std::string& path);

}  // namespace mbobs::models::planar

#pragma once
/// Ground from a point survey: the surveyed points are triangulated in the horizontal plane
/// (2.5-D Delaunay triangulation of (x, y), each vertex carrying its z) and the ground is the
/// piecewise-linear surface over the triangles.
///
/// Inside the convex hull of the survey, the height at (x, y) is the barycentric interpolation
/// on the triangle containing it, and the normal is that triangle's upward unit normal. On an
/// edge or a vertex several triangles contain the point; the one with the lowest index is used,
/// so a query always gives the same answer (the heights agree there anyway; the normals jump,
/// as they do on any triangle mesh).
///
/// Outside the hull the surface is extrapolated so that a vehicle leaving the surveyed area
/// meets defined, continuous ground. With q the nearest point of the hull boundary and G(q) an
/// outward gradient defined along the boundary,
///   z(p) = z_mesh(q) + G(q) · (p − q).
/// G at a hull vertex is the mean of the gradients of the two hull triangles (the triangles
/// owning the hull edges) that meet there, and G varies linearly along each hull edge between
/// its two vertices. So far from the corners the ground continues with the slope of the
/// nearest hull triangles, a survey of a plane extends as that very plane, and z is continuous
/// everywhere (also across the rays from hull vertices, where using one triangle's plane per
/// edge would leave steps). In a corner region (nearest hull point a vertex v) the ground is
/// the plane z_v + G_v · (p − v). The normal outside is the upward unit normal of this surface
/// (from its exact gradient). Caveat: a thin hull triangle has an ill-determined outward slope;
/// survey the boundary of the area (kerb lines) so that hull triangles are well shaped.
///
/// Queries use a uniform grid over the survey's bounding box, built once, each cell listing the
/// triangles whose bounding boxes overlap it (about two triangles per cell): a query inside the
/// hull tests the few triangles of its cell; a query outside scans the hull edges (O(hull
/// size), typically a few per cent of the triangles). Queries are const, allocation-free and
/// thread-safe.
///
/// Sources: Delaunay triangulation as the lower convex hull of the points lifted to the
/// paraboloid z = x² + y² (Edelsbrunner & Seidel, "Voronoi diagrams and arrangements",
/// Discrete Comput. Geom. 1, 1986), computed by Qhull (Barber, Dobkin & Huhdanpaa, "The
/// Quickhull algorithm for convex hulls", ACM TOMS 22(4), 1996; options from the Qhull manual,
/// qh-optq.htm). Orientation predicate and barycentric coordinates as signed areas (e.g.
/// Shewchuk, "Adaptive precision floating-point arithmetic and fast robust geometric
/// predicates", DCG 18, 1997, here in plain floating point). Uniform grid: Akman, Franklin,
/// Kankanhalli & Narayanaswami, "Geometric computing and uniform grid technique", CAD 21, 1989.
#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "survey.hpp"
#include "terrain.hpp"

namespace mbobs::vehicle {

class MeshTerrain final : public Terrain {
public:
  /// Triangulates `survey.points`. Throws InputError naming the source and line for fewer than
  /// 3 points, two points at the same (x, y), all points on one line, or a point too close to
  /// another for the triangulation to keep it.
  explicit MeshTerrain(Survey survey);
  /// readSurvey(file) then the constructor.
  static std::unique_ptr<MeshTerrain> fromSurvey(const std::filesystem::path& file);

  std::string kind() const override { return "mesh"; }
  void query(double x, double y, double& height, Eigen::Vector3d& normal) const override;
  /// The bounding box of the survey.
  std::array<double, 4> extent() const override { return {xMin_, xMax_, yMin_, yMax_}; }

  // For tests, plots and reports.
  const std::vector<SurveyPoint>& points() const { return points_; }
  int triangleCount() const { return static_cast<int>(triangles_.size()); }
  /// Vertex indices (into points()) of triangle t, counter-clockwise seen from above.
  std::array<int, 3> triangle(int t) const { return triangles_[static_cast<std::size_t>(t)].v; }
  /// The triangle used for (x, y): the lowest-index triangle containing it by the orientation
  /// test orient(p, a, b) = (a_x − p_x)(b_y − p_y) − (a_y − p_y)(b_x − p_x) ≥ 0 on its three
  /// edges, or −1 if none does (outside the hull).
  int locate(double x, double y) const;
  /// Hull vertices (indices into points()), counter-clockwise.
  const std::vector<int>& hull() const { return hull_; }
  const std::string& source() const { return source_; }

private:
  struct Triangle {
    std::array<int, 3> v;
    Eigen::Vector2d gradient;  ///< (dz/dx, dz/dy) of the triangle's plane
    Eigen::Vector3d normal;    ///< upward unit normal
  };
  struct HullEdge {
    int a = 0;                  ///< start vertex (index into points_)
    int b = 0;                  ///< end vertex
    int triangle = 0;           ///< the triangle owning the edge
    Eigen::Vector2d direction;  ///< unit vector from a to b
    double length = 0.0;
  };

  int locateInCell(double x, double y, int cell) const;
  int cellOf(double x, double y) const;
  void interpolate(int t, double x, double y, double& height, Eigen::Vector3d& normal) const;
  void extrapolate(double x, double y, double& height, Eigen::Vector3d& normal) const;
  /// triangles_: the Delaunay triangles of points_ (centroid (cx, cy), survey diagonal in m),
  /// counter-clockwise, in a stable order; `whole` starts the messages about the whole survey.
  void triangulate(double cx, double cy, double diagonal, const std::string& whole);
  void refuseUnusedPoints() const;
  void buildHull();
  void buildGrid();

  std::string source_;
  std::vector<SurveyPoint> points_;
  std::vector<Triangle> triangles_;
  std::vector<int> hull_;                     ///< hull vertices, counter-clockwise
  std::vector<HullEdge> hullEdges_;           ///< edge k runs from hull_[k] to hull_[k+1]
  std::vector<Eigen::Vector2d> hullGradient_; ///< G at hull vertex k
  double xMin_ = 0.0, xMax_ = 0.0, yMin_ = 0.0, yMax_ = 0.0;
  int nx_ = 1, ny_ = 1;
  double cellWidth_ = 1.0, cellHeight_ = 1.0;
  std::vector<int> cellStart_;      ///< triangles of cell c: cellTriangles_[cellStart_[c] .. cellStart_[c+1])
  std::vector<int> cellTriangles_;  ///< ascending triangle index within each cell
};

}  // namespace mbobs::vehicle

#include "mesh_terrain.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <numeric>
#include <utility>

#include <libqhull_r/libqhull_r.h>

#include "mbobs/error.hpp"

namespace mbobs::vehicle {

namespace {

// Twice the signed area of (p, a, b): > 0 when p, a, b turn counter-clockwise, i.e. p lies to
// the left of the directed line a -> b. Written so that orient(p, b, a) is exactly
// -orient(p, a, b) (the same two products, subtracted the other way); with the target built
// with -ffp-contract=off no fused multiply-add breaks that. Two triangles sharing an edge
// therefore never both reject a point on it, and at a vertex the two weights that must
// vanish are exactly zero.
inline double orient(double px, double py, double ax, double ay, double bx, double by) {
  return (ax - px) * (by - py) - (ay - py) * (bx - px);
}

inline double orient(double px, double py, const SurveyPoint& a, const SurveyPoint& b) {
  return orient(px, py, a.x, a.y, b.x, b.y);
}

Eigen::Vector3d upwardNormal(const Eigen::Vector2d& gradient) {
  return Eigen::Vector3d(-gradient.x(), -gradient.y(), 1.0).normalized();
}

std::string where(const std::string& source, int line) {
  return line > 0 ? source + ":" + std::to_string(line) : source;
}

std::string xy(const SurveyPoint& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.17g, %.17g)", p.x, p.y);
  return text;
}

// Qhull's state and the stream its messages go to, released whatever happens.
class QhullRun {
public:
  QhullRun() : qh_(std::make_unique<qhT>()) {
    messages_ = open_memstream(&buffer_, &size_);
    qh_zero(qh_.get(), messages_);
  }
  ~QhullRun() {
    if (started_) {
      qh_freeqhull(qh_.get(), !qh_ALL);
      int curlong = 0, totlong = 0;
      qh_memfreeshort(qh_.get(), &curlong, &totlong);
    }
    if (messages_) std::fclose(messages_);
    std::free(buffer_);
  }
  QhullRun(const QhullRun&) = delete;
  QhullRun& operator=(const QhullRun&) = delete;

  int run(std::vector<double>& coordinates, int pointCount, std::string options) {
    started_ = true;
    return qh_new_qhull(qh_.get(), 2, pointCount, coordinates.data(), False, options.data(),
                        messages_, messages_);
  }
  qhT* get() { return qh_.get(); }
  std::string messages() {
    if (!messages_) return "";
    std::fflush(messages_);
    std::string text(buffer_ ? buffer_ : "", size_);
    // The first line says what went wrong; the rest is Qhull's long advice.
    const auto end = text.find('\n');
    return end == std::string::npos ? text : text.substr(0, end);
  }

private:
  std::unique_ptr<qhT> qh_;
  FILE* messages_ = nullptr;
  char* buffer_ = nullptr;
  std::size_t size_ = 0;
  bool started_ = false;
};

/// Two points at one (x, y): the surface would have two heights there. Points closer than
/// 1e-8 of the survey's diagonal (1.4 µm for a 120 m × 80 m car park) count as one position
/// too: Qhull stops separating points about 1e-11 of the size apart, and the margin keeps
/// well clear of that.
void refuseClosePoints(const std::vector<SurveyPoint>& points, const std::string& source, double minimumSpacing) {
  auto at = [&points](int i) -> const SurveyPoint& { return points[static_cast<std::size_t>(i)]; };
  std::vector<int> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int i, int j) {
    if (at(i).x != at(j).x) return at(i).x < at(j).x;
    if (at(i).y != at(j).y) return at(i).y < at(j).y;
    return at(i).line < at(j).line;
  });
  for (std::size_t k = 0; k < order.size(); ++k)
    for (std::size_t m = k + 1; m < order.size() && at(order[m]).x - at(order[k]).x <= minimumSpacing; ++m) {
      const SurveyPoint& p = at(order[k]);
      const SurveyPoint& q = at(order[m]);
      const double distance = std::hypot(q.x - p.x, q.y - p.y);
      if (distance > minimumSpacing) continue;
      const bool qLater = q.line >= p.line;
      const SurveyPoint& later = qLater ? q : p;
      const SurveyPoint& earlier = qLater ? p : q;
      const std::string other = earlier.line > 0 ? "line " + std::to_string(earlier.line) : "another point";
      if (distance == 0.0)
        throw InputError(where(source, later.line) + ": the point " + xy(later) + " repeats the (x, y) of " + other);
      char gap[96];
      std::snprintf(gap, sizeof gap, " lies %.3g m from ", distance);
      char limit[64];
      std::snprintf(limit, sizeof limit, " (closer than %.3g m", minimumSpacing);
      throw InputError(where(source, later.line) + ": the point " + xy(later) + gap + other + limit +
                       ", too close to triangulate); remove one of them");
    }
}

/// All points on one line span no area (Qhull would stop with a precision error).
void refuseCollinear(const std::vector<SurveyPoint>& points, const std::string& whole) {
  const SurveyPoint& p0 = points[0];
  std::size_t far = 0;
  double farthest = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double d = std::hypot(points[i].x - p0.x, points[i].y - p0.y);
    if (d > farthest) farthest = d, far = i;
  }
  const SurveyPoint& p1 = points[far];
  double offLine = 0.0;
  for (const auto& p : points) offLine = std::max(offLine, std::abs(orient(p.x, p.y, p0, p1)) / farthest);
  if (offLine <= 1e-9 * farthest)
    throw InputError(whole + "all " + std::to_string(points.size()) +
                     " points lie on one line in (x, y); a surface needs points spanning an area");
}

}  // namespace

/// Delaunay triangulation of (x, y) by Qhull: "d" Delaunay, "Qt" triangulated output (a
/// square of cocircular points gives two triangles), "Qbb" scale the lifted coordinate,
/// "Qz" add a point at infinity (for cocircular input), "Qc" keep coplanar points, "Q12"
/// allow wide facets. Coordinates relative to the centroid, for conditioning.
void MeshTerrain::triangulate(double cx, double cy, double diagonal, const std::string& whole) {
  const int n = static_cast<int>(points_.size());
  auto at = [this](int i) -> const SurveyPoint& { return points_[static_cast<std::size_t>(i)]; };
  std::vector<double> coordinates(2 * points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    coordinates[2 * i] = points_[i].x - cx;
    coordinates[2 * i + 1] = points_[i].y - cy;
  }
  QhullRun qhull;
  const int status = qhull.run(coordinates, n, "qhull d Qt Qbb Qc Qz Q12");
  if (status != 0)
    throw InputError(whole + "the Delaunay triangulation failed (Qhull exit code " +
                     std::to_string(status) + "): " + qhull.messages());
  qhT* qh = qhull.get();
  for (facetT* facet = qh->facet_list; facet && facet->next; facet = facet->next) {
    if (facet->upperdelaunay) continue;
    std::array<int, 3> v{};
    int count = 0;
    bool ours = true;
    for (void** e = &facet->vertices->e[0].p; *e; ++e) {
      const int id = qh_pointid(qh, static_cast<vertexT*>(*e)->point);
      if (id < 0 || id >= n) ours = false;  // the point at infinity of "Qz"
      if (count < 3) v[static_cast<std::size_t>(count)] = id;
      ++count;
    }
    if (!ours || count != 3) continue;
    const SurveyPoint& a = at(v[0]);
    double area2 = orient(a.x, a.y, at(v[1]), at(v[2]));
    if (area2 < 0.0) {
      std::swap(v[1], v[2]);
      area2 = -area2;
    }
    // "Qt" can leave flat (zero-area) triangles where cocircular points were merged.
    if (area2 <= 1e-13 * diagonal * diagonal) continue;
    const SurveyPoint& b = at(v[1]);
    const SurveyPoint& c = at(v[2]);
    const double dzb = b.z - a.z, dzc = c.z - a.z;
    Triangle t;
    t.v = v;
    t.gradient = Eigen::Vector2d((dzb * (c.y - a.y) - dzc * (b.y - a.y)) / area2,
                                 (dzc * (b.x - a.x) - dzb * (c.x - a.x)) / area2);
    t.normal = upwardNormal(t.gradient);
    triangles_.push_back(t);
  }
  // A stable order independent of Qhull's facet list: by vertex indices.
  std::sort(triangles_.begin(), triangles_.end(), [](const Triangle& s, const Triangle& t) {
    auto key = [](const Triangle& u) {
      std::array<int, 3> k = u.v;
      std::sort(k.begin(), k.end());
      return k;
    };
    return key(s) < key(t);
  });
}

/// Every point a vertex of some triangle (Qhull merges points within its precision).
void MeshTerrain::refuseUnusedPoints() const {
  std::vector<bool> used(points_.size(), false);
  for (const auto& t : triangles_)
    for (int v : t.v) used[static_cast<std::size_t>(v)] = true;
  for (std::size_t i = 0; i < points_.size(); ++i)
    if (!used[i])
      throw InputError(where(source_, points_[i].line) + ": the point " + xy(points_[i]) +
                       " is not a vertex of the triangulation: it lies too close to another point "
                       "(within Qhull's precision); remove one of them");
}

MeshTerrain::MeshTerrain(Survey survey) : source_(std::move(survey.source)), points_(std::move(survey.points)) {
  const int n = static_cast<int>(points_.size());
  const std::string whole = where(source_, survey.lastLine) + ": ";
  if (n < 3)
    throw InputError(whole + "a survey needs at least 3 points, got " + std::to_string(n));

  xMin_ = xMax_ = points_[0].x;
  yMin_ = yMax_ = points_[0].y;
  double cx = 0.0, cy = 0.0;
  for (const auto& p : points_) {
    xMin_ = std::min(xMin_, p.x);
    xMax_ = std::max(xMax_, p.x);
    yMin_ = std::min(yMin_, p.y);
    yMax_ = std::max(yMax_, p.y);
    cx += p.x;
    cy += p.y;
  }
  cx /= n;
  cy /= n;
  const double diagonal = std::hypot(xMax_ - xMin_, yMax_ - yMin_);

  // Points closer than 1e-8 of the survey's diagonal count as one position (refuseClosePoints).
  refuseClosePoints(points_, source_, 1e-8 * diagonal);
  refuseCollinear(points_, whole);
  triangulate(cx, cy, diagonal, whole);
  refuseUnusedPoints();
  buildHull();
  buildGrid();
}

std::unique_ptr<MeshTerrain> MeshTerrain::fromSurvey(const std::filesystem::path& file) {
  return std::make_unique<MeshTerrain>(readSurvey(file));
}

void MeshTerrain::buildHull() {
  // Hull edges are the triangle edges that no other triangle shares (in reverse).
  std::map<std::pair<int, int>, int> edges;
  for (std::size_t t = 0; t < triangles_.size(); ++t)
    for (int k = 0; k < 3; ++k)
      edges[{triangles_[t].v[static_cast<std::size_t>(k)], triangles_[t].v[static_cast<std::size_t>((k + 1) % 3)]}] =
          static_cast<int>(t);
  std::map<int, std::pair<int, int>> next;  // start vertex -> (end vertex, triangle)
  for (const auto& [edge, t] : edges)
    if (!edges.count({edge.second, edge.first})) {
      if (next.count(edge.first))
        throw InputError(source_ + ": the triangulation's boundary is not a simple polygon "
                                   "(nearly cocircular or nearly coincident points?)");
      next[edge.first] = {edge.second, t};
    }
  const int start = next.begin()->first;
  int v = start;
  do {
    const auto found = next.find(v);
    if (found == next.end() || hull_.size() > next.size())
      throw InputError(source_ + ": the triangulation's boundary is not a closed polygon");
    hull_.push_back(v);
    HullEdge e;
    e.a = v;
    e.b = found->second.first;
    e.triangle = found->second.second;
    const SurveyPoint& a = points_[static_cast<std::size_t>(e.a)];
    const SurveyPoint& b = points_[static_cast<std::size_t>(e.b)];
    e.length = std::hypot(b.x - a.x, b.y - a.y);
    e.direction = Eigen::Vector2d(b.x - a.x, b.y - a.y) / e.length;
    hullEdges_.push_back(e);
    v = e.b;
  } while (v != start);
  if (hull_.size() != next.size())
    throw InputError(source_ + ": the triangulation's boundary has more than one loop");

  // The boundary must be the convex hull, which the extrapolation relies on (a point is
  // outside iff it lies to the right of some hull edge). Collinear hull vertices are fine.
  const std::size_t h = hull_.size();
  const double diagonal = std::hypot(xMax_ - xMin_, yMax_ - yMin_);
  for (std::size_t k = 0; k < h; ++k) {
    const SurveyPoint& p = points_[static_cast<std::size_t>(hull_[k])];
    const SurveyPoint& q = points_[static_cast<std::size_t>(hull_[(k + 1) % h])];
    const SurveyPoint& r = points_[static_cast<std::size_t>(hull_[(k + 2) % h])];
    if (orient(r.x, r.y, p, q) < -1e-9 * diagonal * diagonal)
      throw InputError(source_ + ": the triangulation's boundary is not convex");
  }

  hullGradient_.resize(h);
  for (std::size_t k = 0; k < h; ++k) {
    const HullEdge& before = hullEdges_[(k + h - 1) % h];
    const HullEdge& after = hullEdges_[k];
    hullGradient_[k] = 0.5 * (triangles_[static_cast<std::size_t>(before.triangle)].gradient +
                              triangles_[static_cast<std::size_t>(after.triangle)].gradient);
  }
}

void MeshTerrain::buildGrid() {
  const double width = xMax_ - xMin_;
  const double height = yMax_ - yMin_;
  // About two triangles per cell; cells roughly square.
  const int target = std::max(1, triangleCount() / 2);
  const double aspect = width > 0.0 && height > 0.0 ? width / height : 1.0;
  nx_ = std::clamp(static_cast<int>(std::lround(std::sqrt(target * aspect))), 1, target);
  ny_ = std::clamp(static_cast<int>(std::lround(static_cast<double>(target) / nx_)), 1, target);
  cellWidth_ = width > 0.0 ? width / nx_ : 1.0;
  cellHeight_ = height > 0.0 ? height / ny_ : 1.0;

  // A triangle goes into every cell its bounding box overlaps, the box widened a little so
  // that a point accepted by the (rounded) orientation test just outside it is still found.
  const double pad = 1e-9 * std::max(width, height);
  auto cellRange = [&](const Triangle& t, int& ix0, int& ix1, int& iy0, int& iy1) {
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (int v : t.v) {
      const SurveyPoint& p = points_[static_cast<std::size_t>(v)];
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
    const int c0 = cellOf(x0 - pad, y0 - pad);
    const int c1 = cellOf(x1 + pad, y1 + pad);
    ix0 = c0 % nx_, iy0 = c0 / nx_, ix1 = c1 % nx_, iy1 = c1 / nx_;
  };
  const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  cellStart_.assign(cells + 1, 0);
  for (const auto& t : triangles_) {
    int ix0, ix1, iy0, iy1;
    cellRange(t, ix0, ix1, iy0, iy1);
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) ++cellStart_[static_cast<std::size_t>(iy * nx_ + ix) + 1];
  }
  std::partial_sum(cellStart_.begin(), cellStart_.end(), cellStart_.begin());
  cellTriangles_.assign(static_cast<std::size_t>(cellStart_.back()), 0);
  std::vector<int> fill(cellStart_.begin(), cellStart_.end() - 1);
  for (std::size_t t = 0; t < triangles_.size(); ++t) {  // ascending t: each list stays sorted
    int ix0, ix1, iy0, iy1;
    cellRange(triangles_[t], ix0, ix1, iy0, iy1);
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix)
        cellTriangles_[static_cast<std::size_t>(fill[static_cast<std::size_t>(iy * nx_ + ix)]++)] =
            static_cast<int>(t);
  }
}

int MeshTerrain::cellOf(double x, double y) const {
  // Clamped in floating point first (monotone, so a triangle's box and a point in it map to
  // cell ranges that contain each other), then converted.
  const double fx = std::clamp((x - xMin_) / cellWidth_, 0.0, static_cast<double>(nx_ - 1));
  const double fy = std::clamp((y - yMin_) / cellHeight_, 0.0, static_cast<double>(ny_ - 1));
  return static_cast<int>(fy) * nx_ + static_cast<int>(fx);
}

int MeshTerrain::locateInCell(double x, double y, int cell) const {
  const int* first = cellTriangles_.data() + cellStart_[static_cast<std::size_t>(cell)];
  const int* last = cellTriangles_.data() + cellStart_[static_cast<std::size_t>(cell) + 1];
  for (const int* t = first; t != last; ++t) {
    const auto& v = triangles_[static_cast<std::size_t>(*t)].v;
    const SurveyPoint& a = points_[static_cast<std::size_t>(v[0])];
    const SurveyPoint& b = points_[static_cast<std::size_t>(v[1])];
    const SurveyPoint& c = points_[static_cast<std::size_t>(v[2])];
    if (orient(x, y, a, b) >= 0.0 && orient(x, y, b, c) >= 0.0 && orient(x, y, c, a) >= 0.0) return *t;
  }
  return -1;
}

int MeshTerrain::locate(double x, double y) const {
  if (!(x >= xMin_ && x <= xMax_ && y >= yMin_ && y <= yMax_)) return -1;  // also NaN
  return locateInCell(x, y, cellOf(x, y));
}

void MeshTerrain::interpolate(int t, double x, double y, double& height, Eigen::Vector3d& normal) const {
  const Triangle& tri = triangles_[static_cast<std::size_t>(t)];
  const SurveyPoint& a = points_[static_cast<std::size_t>(tri.v[0])];
  const SurveyPoint& b = points_[static_cast<std::size_t>(tri.v[1])];
  const SurveyPoint& c = points_[static_cast<std::size_t>(tri.v[2])];
  // Barycentric coordinates as ratios of signed areas. At a vertex two of them are exactly 0
  // and the third exactly 1, so the surveyed height is reproduced bit for bit.
  const double wa = orient(x, y, b, c);
  const double wb = orient(x, y, c, a);
  const double wc = orient(x, y, a, b);
  const double sum = wa + wb + wc;
  const double la = wa / sum, lb = wb / sum, lc = wc / sum;
  height = la * a.z + lb * b.z + lc * c.z;
  normal = tri.normal;
}

void MeshTerrain::extrapolate(double x, double y, double& height, Eigen::Vector3d& normal) const {
  // Nearest point of the hull boundary; on the way, whether the point is outside at all.
  bool outside = false;
  std::size_t best = 0;
  double bestDistance2 = std::numeric_limits<double>::infinity();
  double bestS = 0.0;
  for (std::size_t k = 0; k < hullEdges_.size(); ++k) {
    const HullEdge& e = hullEdges_[k];
    const SurveyPoint& a = points_[static_cast<std::size_t>(e.a)];
    const SurveyPoint& b = points_[static_cast<std::size_t>(e.b)];
    if (orient(x, y, a, b) < 0.0) outside = true;
    const double s = std::clamp((x - a.x) * e.direction.x() + (y - a.y) * e.direction.y(), 0.0, e.length);
    const double dx = x - (a.x + s * e.direction.x());
    const double dy = y - (a.y + s * e.direction.y());
    const double d2 = dx * dx + dy * dy;
    if (d2 < bestDistance2) bestDistance2 = d2, best = k, bestS = s;
  }

  if (!outside) {
    // Inside the hull (or on it) yet no triangle's test accepted the point: rounding where
    // several triangles meet. Use the triangle of its cell closest to containing it.
    const int cell = cellOf(x, y);
    int chosen = -1;
    double bestScore = -std::numeric_limits<double>::infinity();
    for (int i = cellStart_[static_cast<std::size_t>(cell)]; i < cellStart_[static_cast<std::size_t>(cell) + 1]; ++i) {
      const int t = cellTriangles_[static_cast<std::size_t>(i)];
      const auto& v = triangles_[static_cast<std::size_t>(t)].v;
      const SurveyPoint& a = points_[static_cast<std::size_t>(v[0])];
      const SurveyPoint& b = points_[static_cast<std::size_t>(v[1])];
      const SurveyPoint& c = points_[static_cast<std::size_t>(v[2])];
      const double wa = orient(x, y, b, c), wb = orient(x, y, c, a), wc = orient(x, y, a, b);
      const double score = std::min({wa, wb, wc}) / (wa + wb + wc);
      if (score > bestScore) bestScore = score, chosen = t;
    }
    if (chosen >= 0) {
      interpolate(chosen, x, y, height, normal);
      return;
    }
  }

  const std::size_t h = hullEdges_.size();
  const HullEdge& e = hullEdges_[best];
  Eigen::Vector2d gradient;
  if (bestS <= 0.0 || bestS >= e.length) {
    // Corner region of a hull vertex v: the plane through v with gradient G_v.
    const std::size_t j = bestS <= 0.0 ? best : (best + 1) % h;
    const SurveyPoint& v = points_[static_cast<std::size_t>(hull_[j])];
    gradient = hullGradient_[j];
    height = v.z + gradient.x() * (x - v.x) + gradient.y() * (y - v.y);
  } else {
    // Edge region: z = z_mesh(q) + G(s) · (p − q), G linear in s along the edge.
    const SurveyPoint& a = points_[static_cast<std::size_t>(e.a)];
    const SurveyPoint& b = points_[static_cast<std::size_t>(e.b)];
    const Eigen::Vector2d& g0 = hullGradient_[best];
    const Eigen::Vector2d& g1 = hullGradient_[(best + 1) % h];
    const double u = bestS / e.length;
    const Eigen::Vector2d g = (1.0 - u) * g0 + u * g1;
    const Eigen::Vector2d w(x - (a.x + bestS * e.direction.x()), y - (a.y + bestS * e.direction.y()));
    height = (1.0 - u) * a.z + u * b.z + g.dot(w);
    // Exact gradient: s = (p − a)·t and w = p − a − s t vary with p.
    const double along = (b.z - a.z) / e.length + (g1 - g0).dot(w) / e.length;
    gradient = along * e.direction + (g - g.dot(e.direction) * e.direction);
  }
  normal = upwardNormal(gradient);
}

void MeshTerrain::query(double x, double y, double& height, Eigen::Vector3d& normal) const {
  if (!std::isfinite(x) || !std::isfinite(y)) {
    height = std::numeric_limits<double>::quiet_NaN();
    normal = Eigen::Vector3d::UnitZ();
    return;
  }
  if (x >= xMin_ && x <= xMax_ && y >= yMin_ && y <= yMax_) {
    const int t = locateInCell(x, y, cellOf(x, y));
    if (t >= 0) {
      interpolate(t, x, y, height, normal);
      return;
    }
  }
  extrapolate(x, y, height, normal);
}

}  // namespace mbobs::vehicle

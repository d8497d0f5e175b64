#include "engine/maps/planar.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/core/error.h"

namespace sensable::maps {
namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Projects a polygon onto an axis.
std::pair<double, double> project(const Polygon& p, const Eigen::Vector2d& axis) {
  double lo = p[0].dot(axis), hi = lo;
  for (const auto& v : p) {
    const double d = v.dot(axis);
    lo = std::min(lo, d), hi = std::max(hi, d);
  }
  return {lo, hi};
}

bool separatedByEdgesOf(const Polygon& a, const Polygon& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector2d edge = a[(i + 1) % a.size()] - a[i];
    const Eigen::Vector2d axis(-edge.y(), edge.x());
    if (axis.squaredNorm() == 0) continue;
    const auto [alo, ahi] = project(a, axis);
    const auto [blo, bhi] = project(b, axis);
    if (ahi < blo || bhi < alo) return true;
  }
  return false;
}

// The widest gap between the polygons' projections on the normals of a's edges, in
// metres (negative where every projection overlaps).
double widestGapAlongEdgesOf(const Polygon& a, const Polygon& b) {
  double widest = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector2d edge = a[(i + 1) % a.size()] - a[i];
    const double length = edge.norm();
    if (length == 0) continue;
    const Eigen::Vector2d axis = Eigen::Vector2d(-edge.y(), edge.x()) / length;
    const auto [alo, ahi] = project(a, axis);
    const auto [blo, bhi] = project(b, axis);
    widest = std::max(widest, std::max(blo - ahi, alo - bhi));
  }
  return widest;
}

}  // namespace

Eigen::Vector2d Pose2::apply(const Eigen::Vector2d& local) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {x + c * local.x() - s * local.y(), y + s * local.x() + c * local.y()};
}

Pose2 Pose2::compose(const Pose2& local) const {
  const Eigen::Vector2d p = apply(local.position());
  return {p.x(), p.y(), wrapAngle(yaw + local.yaw)};
}

Pose2 Pose2::relative(const Pose2& other) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double dx = other.x - x, dy = other.y - y;
  return {c * dx + s * dy, -s * dx + c * dy, wrapAngle(other.yaw - yaw)};
}

double wrapAngle(double a) {
  a = std::remainder(a, 2 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2 * std::numbers::pi : a;
}

Polygon rectangle(double hx, double hy) { return {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}}; }

Polygon transformed(const Polygon& polygon, const Pose2& pose) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  Polygon out;
  out.reserve(polygon.size());
  for (const auto& v : polygon) out.emplace_back(pose.x + c * v.x() - s * v.y(), pose.y + s * v.x() + c * v.y());
  return out;
}

Polygon convexHull(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  Polygon hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {  // Andrew's monotone chain, lower then upper
    while (k >= 2 && cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

Polygon grown(const Polygon& polygon, double margin) {
  if (polygon.size() < 3 || margin == 0) return polygon;
  Polygon out;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    // Offsetting both adjacent edges by `margin` moves the vertex along the bisector
    // by margin / cos(half the turn).
    const Eigen::Vector2d e0 = (polygon[i] - polygon[(i + n - 1) % n]).normalized();
    const Eigen::Vector2d e1 = (polygon[(i + 1) % n] - polygon[i]).normalized();
    const Eigen::Vector2d n0(e0.y(), -e0.x()), n1(e1.y(), -e1.x());  // outward for CCW
    const Eigen::Vector2d bisector = (n0 + n1).normalized();
    const double c = std::max(bisector.dot(n0), 0.2);
    out.push_back(polygon[i] + bisector * (margin / c));
  }
  return out;
}

Eigen::AlignedBox2d bounds(const Polygon& polygon) {
  Eigen::AlignedBox2d box;
  for (const auto& v : polygon) box.extend(v);
  return box;
}

bool contains(const Polygon& polygon, const Eigen::Vector2d& p) {
  for (std::size_t i = 0; i < polygon.size(); ++i)
    if (cross(polygon[(i + 1) % polygon.size()] - polygon[i], p - polygon[i]) < 0) return false;
  return !polygon.empty();
}

bool intersects(const Polygon& a, const Polygon& b) {
  if (a.empty() || b.empty()) return false;
  return !separatedByEdgesOf(a, b) && !separatedByEdgesOf(b, a);
}

double separation(const Polygon& a, const Polygon& b) {
  if (a.empty() || b.empty()) return std::numeric_limits<double>::infinity();
  return std::max(widestGapAlongEdgesOf(a, b), widestGapAlongEdgesOf(b, a));
}

double signedArea(const std::vector<Eigen::Vector2d>& outline) {
  double area = 0;
  for (std::size_t i = 0; i < outline.size(); ++i) area += cross(outline[i], outline[(i + 1) % outline.size()]);
  return area / 2;
}

namespace {

// The points' extent along the axis at `angle` (u) and across it (v).
struct Extent {
  Eigen::Vector2d u, v;
  double lo_u = 1e300, hi_u = -1e300, lo_v = 1e300, hi_v = -1e300;
};

Extent extentAlong(const std::vector<Eigen::Vector2d>& outline, double angle) {
  Extent e;
  e.u = {std::cos(angle), std::sin(angle)}, e.v = {-e.u.y(), e.u.x()};
  for (const Eigen::Vector2d& p : outline) {
    e.lo_u = std::min(e.lo_u, p.dot(e.u)), e.hi_u = std::max(e.hi_u, p.dot(e.u));
    e.lo_v = std::min(e.lo_v, p.dot(e.v)), e.hi_v = std::max(e.hi_v, p.dot(e.v));
  }
  return e;
}

}  // namespace

Eigen::Vector2d extentCentre(const std::vector<Eigen::Vector2d>& outline, double angle) {
  const Extent e = extentAlong(outline, angle);
  return (e.lo_u + e.hi_u) / 2 * e.u + (e.lo_v + e.hi_v) / 2 * e.v;
}

Eigen::Vector2d hullCentroid(const std::vector<Eigen::Vector2d>& outline) {
  const Polygon hull = convexHull(outline);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double area = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) {  // triangles fanned from the origin
    const Eigen::Vector2d &a = hull[i], &b = hull[(i + 1) % hull.size()];
    const double twice = cross(a, b);
    area += twice, sum += twice * (a + b);
  }
  if (std::abs(area) > 1e-12) return sum / (3 * area);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : outline) mean += p;
  return outline.empty() ? mean : Eigen::Vector2d(mean / double(outline.size()));
}

Eigen::Vector2d referencePoint(const std::vector<Eigen::Vector2d>& outline, double angle) {
  constexpr double kBar = 3;  // length over width
  const Extent e = extentAlong(outline, angle);
  return e.hi_u - e.lo_u >= kBar * (e.hi_v - e.lo_v) ? extentCentre(outline, angle) : hullCentroid(outline);
}

std::vector<Polygon> triangulate(const std::vector<Eigen::Vector2d>& outline) {
  if (outline.size() < 3) throw InputError("polygon", "vertices", "needs at least three");
  std::vector<Eigen::Vector2d> ring = outline;
  if (signedArea(ring) < 0) std::reverse(ring.begin(), ring.end());
  std::vector<Polygon> triangles;
  while (ring.size() > 3) {
    bool clipped = false;
    for (std::size_t i = 0; i < ring.size() && !clipped; ++i) {
      const std::size_t n = ring.size();
      const auto &a = ring[(i + n - 1) % n], &b = ring[i], &c = ring[(i + 1) % n];
      if (cross(b - a, c - b) <= 0) continue;  // reflex or straight: not an ear
      const Polygon ear{a, b, c};
      bool empty = true;
      for (std::size_t j = 0; j < n && empty; ++j)
        if (j != i && j != (i + 1) % n && j != (i + n - 1) % n && contains(ear, ring[j])) empty = false;
      if (!empty) continue;
      triangles.push_back(ear);
      ring.erase(ring.begin() + std::ptrdiff_t(i));
      clipped = true;
    }
    if (!clipped) throw InputError("polygon", "vertices", "do not form a simple polygon");
  }
  if (std::abs(signedArea(ring)) > 0) triangles.push_back(ring);
  return triangles;
}

}  // namespace sensable::maps

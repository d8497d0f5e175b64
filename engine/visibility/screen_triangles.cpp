#include "engine/visibility/screen_triangles.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>

namespace sensable::visibility {
namespace {

struct Projected {
  double u, v, w;  // framebuffer position and inverse depth
};

// The triangle's form for the pass, or false for one seen edge-on.
bool screenTriangle(const Projected& p0, const Projected& p1, const Projected& p2, ScreenTriangle& out) {
  const Projected p[3] = {p0, p1, p2};
  const double area = (p1.u - p0.u) * (p2.v - p0.v) - (p1.v - p0.v) * (p2.u - p0.u);
  // Below a millionth of a pixel the triangle covers no sample that its neighbours miss.
  if (!(std::abs(area) > 1e-6)) return false;
  const double orientation = area > 0 ? 1.0 : -1.0;
  for (int k = 0; k < 3; ++k) {
    const Projected& a = p[k];
    const Projected& b = p[(k + 1) % 3];
    const double du = b.u - a.u, dv = b.v - a.v, length = std::hypot(du, dv);
    // Inside lies to the left of a -> b for a counter-clockwise (positive) area.
    const double ea = -dv * orientation / length, eb = du * orientation / length;
    out.rows[k][0] = float(ea);
    out.rows[k][1] = float(eb);
    out.rows[k][2] = float(-(ea * a.u + eb * a.v));
  }
  // w = alpha u + beta v + gamma through the three corners (Cramer's rule).
  const double alpha = ((p1.w - p0.w) * (p2.v - p0.v) - (p2.w - p0.w) * (p1.v - p0.v)) / area;
  const double beta = ((p2.w - p0.w) * (p1.u - p0.u) - (p1.w - p0.w) * (p2.u - p0.u)) / area;
  out.rows[3][0] = float(alpha);
  out.rows[3][1] = float(beta);
  out.rows[3][2] = float(p0.w - alpha * p0.u - beta * p0.v);
  out.rows[0][3] = float(std::min({p0.u, p1.u, p2.u}));
  out.rows[1][3] = float(std::min({p0.v, p1.v, p2.v}));
  out.rows[2][3] = float(std::max({p0.u, p1.u, p2.u}));
  out.rows[3][3] = float(std::max({p0.v, p1.v, p2.v}));
  return true;
}

}  // namespace

namespace {

// The triangle cut at the near plane (Sutherland-Hodgman against z >= near: three or
// four corners are kept), projected; returns the corner count, 0 when none is beyond.
int projectCut(const Eigen::Vector3f* t, const geometry::CameraModel& camera, double near_plane, Projected* p) {
  Eigen::Vector3d kept[4];
  int count = 0;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d a = t[k].cast<double>(), b = t[(k + 1) % 3].cast<double>();
    const bool a_in = a.z() >= near_plane, b_in = b.z() >= near_plane;
    if (a_in) kept[count++] = a;
    if (a_in != b_in) kept[count++] = a + (b - a) * ((near_plane - a.z()) / (b.z() - a.z()));
  }
  if (count < 3) return 0;
  for (int k = 0; k < count; ++k) {
    const double w = 1.0 / std::max(kept[k].z(), near_plane);  // the cut's corners lie on the plane, up to rounding
    p[k] = {camera.fx * kept[k].x() * w + camera.cx + 0.5, camera.fy * kept[k].y() * w + camera.cy + 0.5, w};
  }
  return count;
}

}  // namespace

int appendScreenTriangles(const Eigen::Vector3f* t, const geometry::CameraModel& camera, double near_plane, double far_plane,
                          std::vector<ScreenTriangle>& out) {
  if (std::min({t[0].z(), t[1].z(), t[2].z()}) >= far_plane) return 0;
  Projected p[4];
  const int count = projectCut(t, camera, near_plane, p);
  int appended = 0;
  for (int k = 1; k + 1 < count; ++k) {  // a fan from the first corner
    ScreenTriangle triangle;
    if (screenTriangle(p[0], p[k], p[k + 1], triangle)) {
      out.push_back(triangle);
      ++appended;
    }
  }
  return appended;
}

PlaneRegion projectedBoundsWithin(const Eigen::Vector3f* t, const geometry::CameraModel& camera, double near_plane,
                                  const PlaneRegion& rect) {
  Projected p[4];
  const int count = projectCut(t, camera, near_plane, p);
  // Each side adds a corner at most: four sides take a quadrilateral to eight.
  std::array<Eigen::Vector2d, 8> polygon, kept;
  int size = count;
  for (int k = 0; k < count; ++k) polygon[std::size_t(k)] = {p[k].u, p[k].v};
  // Sutherland-Hodgman against the rectangle's four sides: (axis, bound, keep above).
  const std::array<std::tuple<int, double, bool>, 4> sides{
      {{0, rect.u0, true}, {0, rect.u1, false}, {1, rect.v0, true}, {1, rect.v1, false}}};
  for (const auto& [axis, bound, above] : sides) {
    int next = 0;
    for (int k = 0; k < size; ++k) {
      const Eigen::Vector2d& a = polygon[std::size_t(k)];
      const Eigen::Vector2d& b = polygon[std::size_t((k + 1) % size)];
      const bool a_in = above ? a[axis] >= bound : a[axis] <= bound, b_in = above ? b[axis] >= bound : b[axis] <= bound;
      if (a_in) kept[std::size_t(next++)] = a;
      if (a_in != b_in) kept[std::size_t(next++)] = a + (b - a) * ((bound - a[axis]) / (b[axis] - a[axis]));
    }
    polygon = kept;
    size = next;
  }
  PlaneRegion bounds{1e30, 1e30, -1e30, -1e30};
  for (int k = 0; k < size; ++k) {
    const Eigen::Vector2d& q = polygon[std::size_t(k)];
    bounds = {std::min(bounds.u0, q.x()), std::min(bounds.v0, q.y()), std::max(bounds.u1, q.x()), std::max(bounds.v1, q.y())};
  }
  return bounds;
}

}  // namespace sensable::visibility

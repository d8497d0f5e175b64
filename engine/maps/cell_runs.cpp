#include "engine/maps/cell_runs.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sensable::maps {

// Each row's band [y0, y1] is closed: its x-range holds the vertices inside it and
// the points where edges cross its two lines. Walking each edge over the lines it
// crosses costs O(vertices + rows), not O(vertices x rows).
Coverage coveredCells(const Polygon& polygon, const GridGeometry& g) {
  Coverage out;
  if (polygon.empty()) return out;
  const Eigen::AlignedBox2d box = bounds(polygon);
  const Eigen::Vector2d top = g.extentMax();
  out.off_map = (box.min().array() < g.origin.array()).any() || (box.max().array() > top.array()).any();
  const int r0 = std::max(0, int(std::floor((box.min().y() - g.origin.y()) / g.resolution)));
  const int r1 = std::min(g.rows - 1, int(std::floor((box.max().y() - g.origin.y()) / g.resolution)));
  if (r0 > r1) return out;
  const auto y0 = [&](int r) { return g.origin.y() + r * g.resolution; };
  const auto y1 = [&](int r) { return y0(r) + g.resolution; };
  constexpr double kInf = std::numeric_limits<double>::infinity();
  thread_local std::vector<double> lo, hi;
  lo.assign(std::size_t(r1 - r0 + 1), kInf), hi.assign(std::size_t(r1 - r0 + 1), -kInf);
  const auto extend = [&](int r, double x) {
    if (r < r0 || r > r1) return;
    lo[std::size_t(r - r0)] = std::min(lo[std::size_t(r - r0)], x), hi[std::size_t(r - r0)] = std::max(hi[std::size_t(r - r0)], x);
  };
  const auto row = [&](double y) { return int(std::floor((y - g.origin.y()) / g.resolution)); };
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    // The vertex, in every band that holds it (two where it lies on a line).
    for (int r = row(a.y()) - 1; r <= row(a.y()) + 1; ++r)
      if (a.y() >= y0(r) && a.y() <= y1(r)) extend(r, a.x());
    // The lines strictly between the edge's ends: line k is y0(k) for row k and
    // y1(k - 1) for row k - 1 (the same height, computed as each row computes it).
    const auto crossing = [&](double y) { return a.x() + (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y()); };
    const int k0 = row(std::min(a.y(), b.y())), k1 = row(std::max(a.y(), b.y())) + 1;
    for (int k = std::max(k0, r0); k <= std::min(k1, r1 + 1); ++k) {
      if (const double y = y0(k); (a.y() - y) * (b.y() - y) < 0) extend(k, crossing(y));
      if (const double y = y1(k - 1); (a.y() - y) * (b.y() - y) < 0) extend(k - 1, crossing(y));
    }
  }
  out.runs.reserve(std::size_t(r1 - r0 + 1));
  for (int r = r0; r <= r1; ++r) {
    if (!(lo[std::size_t(r - r0)] <= hi[std::size_t(r - r0)])) continue;
    const int c0 = std::max(0, int(std::floor((lo[std::size_t(r - r0)] - g.origin.x()) / g.resolution)));
    const int c1 = std::min(g.cols - 1, int(std::floor((hi[std::size_t(r - r0)] - g.origin.x()) / g.resolution)));
    if (c0 <= c1) out.runs.push_back({r, c0, c1});
  }
  return out;
}

}  // namespace sensable::maps

#include "engine/maps/cell_runs.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sensable::maps {
namespace {

// The x-range of a convex polygon within the horizontal band [y0, y1].
bool xRangeInBand(const Polygon& p, double y0, double y1, double& lo, double& hi) {
  lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d& a = p[i];
    const Eigen::Vector2d& b = p[(i + 1) % p.size()];
    if (a.y() >= y0 && a.y() <= y1) lo = std::min(lo, a.x()), hi = std::max(hi, a.x());
    for (double y : {y0, y1}) {
      if ((a.y() - y) * (b.y() - y) < 0) {
        const double x = a.x() + (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y());
        lo = std::min(lo, x), hi = std::max(hi, x);
      }
    }
  }
  return lo <= hi;
}

}  // namespace

Coverage coveredCells(const Polygon& polygon, const GridGeometry& g) {
  Coverage out;
  if (polygon.empty()) return out;
  const Eigen::AlignedBox2d box = bounds(polygon);
  const Eigen::Vector2d top = g.extentMax();
  out.off_map = (box.min().array() < g.origin.array()).any() || (box.max().array() > top.array()).any();
  const int r0 = std::max(0, int(std::floor((box.min().y() - g.origin.y()) / g.resolution)));
  const int r1 = std::min(g.rows - 1, int(std::floor((box.max().y() - g.origin.y()) / g.resolution)));
  for (int r = r0; r <= r1; ++r) {
    const double y0 = g.origin.y() + r * g.resolution, y1 = y0 + g.resolution;
    double lo, hi;
    if (!xRangeInBand(polygon, y0, y1, lo, hi)) continue;
    const int c0 = std::max(0, int(std::floor((lo - g.origin.x()) / g.resolution)));
    const int c1 = std::min(g.cols - 1, int(std::floor((hi - g.origin.x()) / g.resolution)));
    if (c0 <= c1) out.runs.push_back({r, c0, c1});
  }
  return out;
}

}  // namespace sensable::maps

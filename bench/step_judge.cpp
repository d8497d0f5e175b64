#include "bench/step_judge.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sensable::bench {
namespace {

// What stands at one point of the world.
struct Ground {
  bool off_map = false, keepout = false;
  double height = 0;  // terrain, raised by any obstacle there (keep-out ones too, for the swing)
};

Ground groundAt(const maps::GridMap& terrain, const std::vector<maps::Obstacle>& standing, const Eigen::Vector2d& p) {
  Ground g;
  const maps::GridGeometry& geometry = terrain.geometry();
  const maps::Cell cell = geometry.cellOf(p);
  if (!geometry.inside(cell)) return g.off_map = true, g;
  if (terrain.has(maps::kHeight)) g.height = terrain.layer(maps::kHeight)(cell.row, cell.col);
  if (terrain.has(maps::kOccupancy) && terrain.layer(maps::kOccupancy)(cell.row, cell.col) >= 0.5f) g.keepout = true;
  for (const maps::Obstacle& o : standing) {
    const maps::Pose2 local = o.pose.relative({p.x(), p.y(), 0});
    for (const maps::ObstaclePiece& piece : o.pieces) {
      if (!maps::contains(piece.outline, {local.x, local.y})) continue;
      g.height = std::max(g.height, piece.top);
      g.keepout |= o.kind == maps::ObstacleKind::Keepout;
    }
  }
  return g;
}

// Calls visit(point) for the points of a quarter-cell grid inside `polygon`.
template <typename Visit>
void samplePolygon(const maps::Polygon& polygon, double spacing, Visit&& visit) {
  Eigen::Vector2d lo = polygon.front(), hi = polygon.front();
  for (const auto& v : polygon) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  for (double y = lo.y() + spacing / 2; y < hi.y(); y += spacing)
    for (double x = lo.x() + spacing / 2; x < hi.x(); x += spacing)
      if (maps::contains(polygon, {x, y})) visit(Eigen::Vector2d(x, y));
}

}  // namespace

JudgedStep judgeStep(const robots::RobotModel& robot, const maps::GridMap& terrain, const std::vector<maps::Obstacle>& standing,
                     const planners::Foothold& stance, const planners::Foothold& from, const maps::Pose2& landing) {
  JudgedStep j;
  const double spacing = terrain.geometry().resolution / 4;
  const maps::Polygon sole = maps::transformed(robot.sole(), landing);
  double low = std::numeric_limits<double>::infinity(), high = -low;
  bool off_map = false, keepout = false;
  samplePolygon(sole, spacing, [&](const Eigen::Vector2d& p) {
    const Ground g = groundAt(terrain, standing, p);
    off_map |= g.off_map, keepout |= g.keepout;
    low = std::min(low, g.height), high = std::max(high, g.height);
  });
  j.z = high;
  std::vector<Eigen::Vector2d> corners = maps::transformed(robot.sole(), from.pose);
  for (const auto& c : sole) corners.push_back(c);
  j.swept = maps::convexHull(corners);
  const double length = std::hypot(landing.x - from.pose.x, landing.y - from.pose.y);
  j.duration = robot.step_duration + robot.slow_per_metre * std::max(0.0, length - robot.nominal_step_length) +
               robot.slow_per_metre_height * std::abs(j.z - from.z);
  if (off_map) return j.fault = "off the map", j;
  if (keepout) return j.fault = "on an obstacle", j;
  if (high - low > robot.max_height_range + 1e-6) return j.fault = "on uneven ground", j;
  if (j.z - stance.z > robot.max_step_up + 1e-6) return j.fault = "step up too high", j;
  if (stance.z - j.z > robot.max_step_down + 1e-6) return j.fault = "step down too deep", j;
  const double clear = std::max(j.z, from.z) + robot.leg_clearance + 1e-6;
  bool hits = false;
  samplePolygon(j.swept, spacing, [&](const Eigen::Vector2d& p) {
    const Ground g = groundAt(terrain, standing, p);
    hits |= g.off_map || g.height > clear;
  });
  if (hits) j.fault = "swing leg would hit an obstacle";
  return j;
}

}  // namespace sensable::bench

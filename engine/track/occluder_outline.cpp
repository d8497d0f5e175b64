#include "engine/track/occluder_outline.h"

#include <algorithm>
#include <cmath>

#include "engine/maps/planar.h"
#include "engine/track/control_nodes.h"

namespace sensable::track {

std::optional<OccluderOutline> boxOutline(const geometry::CameraModel& camera, const Eigen::AlignedBox3d& box,
                                          const Eigen::Isometry3d& cam_T_box, double near_plane) {
  Eigen::Vector3d corner[8];
  for (int c = 0; c < 8; ++c) corner[c] = cam_T_box * box.corner(Eigen::AlignedBox3d::CornerType(c));
  std::vector<Eigen::Vector2d> points;
  std::vector<double> depths;
  const auto keep = [&](const Eigen::Vector3d& p) {
    points.emplace_back(camera.fx * p.x() / p.z() + camera.cx, camera.fy * p.y() / p.z() + camera.cy);
    depths.push_back(p.z());
  };
  for (int a = 0; a < 8; ++a) {
    if (corner[a].z() > near_plane) keep(corner[a]);
    for (int bit = 1; bit < 8; bit <<= 1) {  // the box's edges join corners one bit apart
      const int b = a | bit;
      if (b == a) continue;
      const double za = corner[a].z() - near_plane, zb = corner[b].z() - near_plane;
      if ((za > 0) != (zb > 0)) {
        Eigen::Vector3d cut = corner[a] + (corner[b] - corner[a]) * (za / (za - zb));
        cut.z() = near_plane;
        keep(cut);
      }
    }
  }
  if (points.size() < 3) return std::nullopt;
  OccluderOutline outline;
  outline.hull = maps::convexHull(points);
  for (const Eigen::Vector2d& h : outline.hull) {  // the hull keeps input points as they are
    const auto at = std::find(points.begin(), points.end(), h);
    outline.depth.push_back(depths[std::size_t(at - points.begin())]);
  }
  if (outline.hull.size() < 3) return std::nullopt;  // seen edge-on
  return outline;
}

bool crossesInFront(const OccluderOutline& outline, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double depth) {
  const Eigen::Vector2d ab = b - a;
  const std::size_t n = outline.hull.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = outline.hull[i];
    const Eigen::Vector2d pq = outline.hull[(i + 1) % n] - p;
    const double denominator = ab.x() * pq.y() - ab.y() * pq.x();
    if (std::abs(denominator) < 1e-12) continue;  // parallel: a neighbouring edge crosses instead
    const Eigen::Vector2d ap = p - a;
    const double t = (ap.x() * pq.y() - ap.y() * pq.x()) / denominator;  // along a -> b
    const double s = (ap.x() * ab.y() - ap.y() * ab.x()) / denominator;  // along the hull edge
    if (t < 0 || t > 1 || s < 0 || s > 1) continue;
    const double inverse = (1 - s) / outline.depth[i] + s / outline.depth[(i + 1) % n];
    if (1 / inverse < depth) return true;
  }
  return false;
}

void dropNodesNearOutlines(std::span<const OccluderOutline> outlines, double cutoff, std::vector<ControlNode>& nodes) {
  if (outlines.empty()) return;
  const auto misled = [&](const ControlNode& node) {
    const Eigen::Vector2d reach = cutoff * node.normal;
    return std::any_of(outlines.begin(), outlines.end(), [&](const OccluderOutline& o) {
      return crossesInFront(o, node.pixel - reach, node.pixel + reach, node.depth);
    });
  };
  nodes.erase(std::remove_if(nodes.begin(), nodes.end(), misled), nodes.end());
}

}  // namespace sensable::track

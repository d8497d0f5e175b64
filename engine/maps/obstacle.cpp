#include "engine/maps/obstacle.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"

namespace sensable::maps {
namespace {

void checkPose(const std::string& name, const Pose2& pose) {
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw))
    throw InputError("obstacle '" + name + "'", "pose", "must be finite");
}

void checkTop(const std::string& name, double top) {
  if (!(top >= 0) || !std::isfinite(top)) throw InputError("obstacle '" + name + "'", "height", "must be finite and not negative");
}

// Convex, either winding: its own hull, with every vertex a corner and the same area
// (which a self-crossing star with the same corners lacks).
bool isConvex(const std::vector<Eigen::Vector2d>& outline) {
  const Polygon hull = convexHull(outline);
  const double area = std::abs(signedArea(outline));
  return hull.size() == outline.size() && std::abs(signedArea(hull) - area) <= 1e-9 * area;
}

}  // namespace

Pose2 Obstacle::poseAt(double t) const {
  return {pose.x + velocity.x() * t, pose.y + velocity.y() * t, wrapAngle(pose.yaw + angular_velocity * t)};
}

Obstacle Obstacle::box(std::string name, double half_x, double half_y, double top, const Pose2& pose) {
  if (!(half_x > 0) || !(half_y > 0) || !std::isfinite(half_x) || !std::isfinite(half_y))
    throw InputError("obstacle '" + name + "'", "size", "must be positive and finite");
  checkTop(name, top);
  checkPose(name, pose);
  Obstacle o;
  o.name = std::move(name);
  o.pieces.push_back({rectangle(half_x, half_y), top});
  o.pose = pose;
  return o;
}

Obstacle Obstacle::polygon(std::string name, const std::vector<Eigen::Vector2d>& outline, double top, const Pose2& pose) {
  checkTop(name, top);
  checkPose(name, pose);
  for (const auto& v : outline)
    if (!v.allFinite()) throw InputError("obstacle '" + name + "'", "outline", "must be finite");
  if (outline.size() >= 3 && std::abs(signedArea(outline)) < 1e-12)
    throw InputError("obstacle '" + name + "'", "outline", "has no area");
  Obstacle o;
  o.name = std::move(name);
  if (isConvex(outline)) {  // one piece: fewer separating-axis tests than its triangles
    Polygon ccw = outline;
    if (signedArea(ccw) < 0) std::reverse(ccw.begin(), ccw.end());
    o.pieces.push_back({std::move(ccw), top});
    o.pose = pose;
    return o;
  }
  try {
    for (Polygon& t : triangulate(outline)) o.pieces.push_back({std::move(t), top});
  } catch (const InputError& e) {
    throw InputError("obstacle '" + o.name + "'", "outline", e.what());
  }
  o.pose = pose;
  return o;
}

Obstacle Obstacle::mesh(std::string name, const std::vector<Eigen::Vector3d>& vertices,
                        const std::vector<Eigen::Vector3i>& triangles, const Pose2& pose) {
  checkPose(name, pose);
  Obstacle o;
  o.name = std::move(name);
  o.pose = pose;
  for (const Eigen::Vector3i& t : triangles) {
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || std::size_t(t[k]) >= vertices.size())
        throw InputError("obstacle '" + o.name + "'", "triangles", "index " + std::to_string(t[k]) + " out of range");
    const Eigen::Vector3d &a = vertices[std::size_t(t[0])], &b = vertices[std::size_t(t[1])], &c = vertices[std::size_t(t[2])];
    if (!a.allFinite() || !b.allFinite() || !c.allFinite()) throw InputError("obstacle '" + o.name + "'", "vertices", "must be finite");
    Polygon flat = convexHull({a.head<2>(), b.head<2>(), c.head<2>()});
    if (flat.size() < 3) continue;  // a vertical face: its edges belong to neighbouring faces
    o.pieces.push_back({std::move(flat), std::max({a.z(), b.z(), c.z(), 0.0})});
  }
  if (o.pieces.empty()) throw InputError("obstacle '" + o.name + "'", "triangles", "none has an area seen from above");
  return o;
}

}  // namespace sensable::maps

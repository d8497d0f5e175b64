#include "engine/geometry/ground_plane.h"

#include <Eigen/LU>

#include <cmath>

#include "engine/core/error.h"

namespace sensable::geometry {

GroundPlane::GroundPlane(const CameraModel& camera, const Eigen::Isometry3d& world_to_camera) : world_to_camera_(world_to_camera) {
  camera.validate("ground plane camera");
  validatePose(world_to_camera, "ground plane camera");
  Eigen::Matrix3d k;
  k << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1;
  Eigen::Matrix3d m;
  m.col(0) = world_to_camera.linear().col(0);
  m.col(1) = world_to_camera.linear().col(1);
  m.col(2) = world_to_camera.translation();
  floor_to_pixel_ = k * m;
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(floor_to_pixel_);
  if (!lu.isInvertible() || std::abs(floor_to_pixel_.determinant()) < 1e-12 * floor_to_pixel_.cwiseAbs().maxCoeff())
    throw InputError("ground plane camera", "pose", "sees the floor edge-on (the camera centre lies on the floor)");
  pixel_to_floor_ = lu.inverse();
}

Eigen::Vector2d GroundPlane::toPixel(const Eigen::Vector2d& floor) const {
  return (floor_to_pixel_ * floor.homogeneous()).hnormalized();
}

bool GroundPlane::toFloor(const Eigen::Vector2d& pixel, Eigen::Vector2d& floor) const {
  const Eigen::Vector3d p = pixel_to_floor_ * pixel.homogeneous();
  if (std::abs(p.z()) < 1e-15) return false;
  floor = p.hnormalized();
  // The back-projected point must lie in front of the camera, not behind it.
  return (world_to_camera_ * Eigen::Vector3d(floor.x(), floor.y(), 0)).z() > 0;
}

}  // namespace sensable::geometry

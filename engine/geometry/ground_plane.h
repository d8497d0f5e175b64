#pragma once
// The floor seen by a calibrated camera (thesis §5.1): with world points on the plane
// Z = 0, projection reduces to a homography H = K [r1 r2 t], where r1, r2 are the first
// two columns of the world-to-camera rotation and t its translation (the thesis's
// [m1 m2 m4] of the projection matrix). Distortion is left to the front end, which
// undistorts first.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>

#include "engine/geometry/camera.h"
#include "engine/geometry/se3.h"

namespace sensable::geometry {

class GroundPlane {
 public:
  // `world_to_camera` maps world points (z up, the floor at z = 0) into the camera
  // frame. Refuses a bad pose (validatePose, se3.h) and a camera that looks along the floor.
  GroundPlane(const CameraModel& camera, const Eigen::Isometry3d& world_to_camera);

  const Eigen::Matrix3d& homography() const { return floor_to_pixel_; }  // floor (X, Y, 1) -> pixel
  const Eigen::Matrix3d& inverse() const { return pixel_to_floor_; }
  Eigen::Vector2d toPixel(const Eigen::Vector2d& floor) const;
  // The floor point seen at a pixel; false when the pixel's ray misses the floor
  // (at or above the horizon).
  bool toFloor(const Eigen::Vector2d& pixel, Eigen::Vector2d& floor) const;

 private:
  Eigen::Matrix3d floor_to_pixel_, pixel_to_floor_;
  Eigen::Isometry3d world_to_camera_;
};

}  // namespace sensable::geometry

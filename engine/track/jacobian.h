#pragma once
// The tracking Jacobian of one control node (thesis eq. 6.3-6.5, and 6.22-6.23 for a
// moving camera): how each of the six generating motions moves the node's projection
// along its image edge normal. The tracker works on undistorted images, so the
// projection is the pinhole part of the camera model.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/geometry/camera.h"
#include "engine/geometry/se3.h"

namespace sensable::track {

// Where the generating motions act: at the object (cam_T_obj <- cam_T_obj exp(mu)),
// or at the camera (cam_T_obj <- exp(mu) cam_T_obj).
enum class MotionFrame { Object, Camera };

// d(n . pixel)/d(mu) at mu = 0 for model point `point` (object frame) seen at cam_T_obj;
// `normal` is the unit image normal of the projected edge.
geometry::Vector6d nodeJacobian(const geometry::CameraModel& camera, const Eigen::Isometry3d& cam_T_obj,
                                const Eigen::Vector3d& point, const Eigen::Vector2d& normal, MotionFrame frame);

// Applies a recovered motion vector to a pose in the given frame.
Eigen::Isometry3d applyMotion(const Eigen::Isometry3d& cam_T_obj, const geometry::Vector6d& mu, MotionFrame frame);

}  // namespace sensable::track

#pragma once
// Camera trajectories for synthetic sequences (world frame z up, metres; cameras in
// OpenCV's convention: x right, y down, z forward). Each samples world_T_cam at a
// frame rate around a target point the camera keeps in view.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace sensable::render {

struct CameraSample {
  double time = 0;  // seconds
  Eigen::Isometry3d world_T_cam = Eigen::Isometry3d::Identity();
};

struct TrajectoryOptions {
  // semicircle | tripod | walking | handheld | keyframes:FILE
  std::string type = "semicircle";
  double fps = 30;
  double duration = 0;  // seconds; 0: the type's own (semicircle 23 s, walking 12 s, others 10 s)
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // what the camera looks at
  Eigen::Vector3d front = -Eigen::Vector3d::UnitX();  // horizontal direction from the target towards the camera's side
  unsigned seed = 1;
};

// A camera at `eye` looking at `target` with world z up (image rows down).
Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

// The thesis's accuracy run (§6.7: 23 s on a semicircle around the object, distance
// and height varying); a tripod (static, for jitter); a walking humanoid's head camera
// (0.7 s step cycle: lateral sway, head bob and shake, approaching the target); a
// handheld random walk; or keyframes from a file ("t x y z qw qx qy qz" per line:
// world_T_cam, interpolated linearly and by slerp). Throws InputError for an unknown
// type or a bad keyframe file (naming the line).
std::vector<CameraSample> makeTrajectory(const TrajectoryOptions& options);

}  // namespace sensable::render

#pragma once
// The discrete extended Kalman filter of thesis §6.5: a 12-D state, the pose on SE(3)
// and a twist, with constant-velocity prediction (eq. 6.13-6.14) and pose
// measurements whose covariance comes from the tracking Jacobian (eq. 6.15-6.18,
// 6.20). For a moving camera (§6.5.4) the filter keeps the inverse pose, the camera
// relative to the object, and expects R from camera-side generators.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/geometry/se3.h"
#include "engine/track/jacobian.h"

namespace sensable::track {

using Matrix12d = Eigen::Matrix<double, 12, 12>;

struct PoseFilterOptions {
  MotionFrame frame = MotionFrame::Object;  // Camera: a moving camera, static objects
  double process_noise = 1e-2;              // sigma_p^2: unmodelled acceleration per second
};

class PoseFilter {
 public:
  explicit PoseFilter(const PoseFilterOptions& options = {}) : options_(options) {}

  // Starts from a measured cam_T_obj, at rest, with P0 = I.
  void reset(const Eigen::Isometry3d& cam_T_obj);
  bool initialised() const { return initialised_; }

  // Constant-velocity step over dt seconds.
  void predict(double dt);
  // Folds in a measured cam_T_obj with covariance R (in the filter's motion frame).
  void update(const Eigen::Isometry3d& cam_T_obj, const geometry::Matrix6d& measurement_covariance);

  // The filter's cam_T_obj (after predict: the prior to start tracking from).
  Eigen::Isometry3d pose() const;
  // Velocity in the filter's frame (object or camera generators), per second.
  const geometry::Vector6d& twist() const { return twist_; }
  const Matrix12d& covariance() const { return covariance_; }
  const PoseFilterOptions& options() const { return options_; }

 private:
  PoseFilterOptions options_;
  bool initialised_ = false;
  Eigen::Isometry3d state_ = Eigen::Isometry3d::Identity();  // E_K: cam_T_obj, or obj_T_cam for a moving camera
  geometry::Vector6d twist_ = geometry::Vector6d::Zero();
  Matrix12d covariance_ = Matrix12d::Identity();
};

}  // namespace sensable::track

#include "engine/track/pose_filter.h"

#include <Eigen/LU>

#include "engine/core/error.h"

namespace sensable::track {

void PoseFilter::reset(const Eigen::Isometry3d& cam_T_obj) {
  state_ = options_.frame == MotionFrame::Object ? cam_T_obj : cam_T_obj.inverse();
  twist_.setZero();
  covariance_.setIdentity();
  initialised_ = true;
}

void PoseFilter::predict(double dt) {
  if (!initialised_) throw Error("pose filter: predict() before reset()");
  if (!(dt >= 0) || !std::isfinite(dt)) throw Error("pose filter: the time step must be finite and non-negative");
  state_ = state_ * geometry::expSE3(twist_ * dt);  // eq. 6.13
  Matrix12d f = Matrix12d::Identity();
  f.topRightCorner<6, 6>() = dt * geometry::Matrix6d::Identity();
  covariance_ = f * covariance_ * f.transpose();  // eq. 6.14
  covariance_.bottomRightCorner<6, 6>() += options_.process_noise * dt * geometry::Matrix6d::Identity();
}

void PoseFilter::update(const Eigen::Isometry3d& cam_T_obj, const geometry::Matrix6d& r) {
  if (!initialised_) throw Error("pose filter: update() before reset()");
  const Eigen::Isometry3d measured = options_.frame == MotionFrame::Object ? cam_T_obj : cam_T_obj.inverse();
  const geometry::Vector6d innovation = geometry::logSE3(state_.inverse() * measured);  // eq. 6.15, 6.21
  // H = [I6 0]: only the pose is measured.
  const geometry::Matrix6d s = covariance_.topLeftCorner<6, 6>() + r;
  const Eigen::FullPivLU<geometry::Matrix6d> lu(s);
  if (!lu.isInvertible()) throw Error("pose filter: the innovation covariance is singular");
  const Eigen::Matrix<double, 12, 6> gain = covariance_.leftCols<6>() * lu.inverse();  // eq. 6.17
  const Eigen::Matrix<double, 12, 1> correction = gain * innovation;
  state_ = state_ * geometry::expSE3(correction.head<6>());  // eq. 6.16
  twist_ += correction.tail<6>();
  Matrix12d ikh = Matrix12d::Identity();
  ikh.leftCols<6>() -= gain;
  covariance_ = ikh * covariance_;  // eq. 6.18
}

Eigen::Isometry3d PoseFilter::pose() const { return options_.frame == MotionFrame::Object ? state_ : state_.inverse(); }

}  // namespace sensable::track

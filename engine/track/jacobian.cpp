#include "engine/track/jacobian.h"

namespace sensable::track {

geometry::Vector6d nodeJacobian(const geometry::CameraModel& camera, const Eigen::Isometry3d& cam_T_obj,
                                const Eigen::Vector3d& point, const Eigen::Vector2d& normal, MotionFrame frame) {
  const Eigen::Vector3d p = cam_T_obj * point;  // camera frame
  // Pixel motion per camera-frame point motion (the derivative of x = u/w, y = v/w).
  Eigen::Matrix<double, 2, 3> pixel;
  pixel << camera.fx / p.z(), 0, -camera.fx * p.x() / (p.z() * p.z()), 0, camera.fy / p.z(), -camera.fy * p.y() / (p.z() * p.z());
  // Camera-frame point motion per generator: a twist (v, w) moves a point q by v + w x q,
  // q in the frame the generators act in, then carried into the camera frame.
  Eigen::Matrix<double, 3, 6> motion;
  if (frame == MotionFrame::Object) {
    const Eigen::Matrix3d r = cam_T_obj.linear();
    motion.leftCols<3>() = r;
    motion.rightCols<3>() = -r * geometry::skew(point);
  } else {
    motion.leftCols<3>() = Eigen::Matrix3d::Identity();
    motion.rightCols<3>() = -geometry::skew(p);
  }
  return (normal.transpose() * pixel * motion).transpose();
}

Eigen::Isometry3d applyMotion(const Eigen::Isometry3d& cam_T_obj, const geometry::Vector6d& mu, MotionFrame frame) {
  return frame == MotionFrame::Object ? cam_T_obj * geometry::expSE3(mu) : geometry::expSE3(mu) * cam_T_obj;
}

}  // namespace sensable::track

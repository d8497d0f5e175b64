#include "engine/geometry/projection.h"

#include <Eigen/LU>

namespace sensable::geometry {

Eigen::Vector2d distortNormalized(const CameraModel& camera, const Eigen::Vector2d& n) {
  const std::vector<double>& d = camera.distortion;  // k1 k2 p1 p2 [k3 [k4 k5 k6]]
  auto coefficient = [&d](std::size_t i) { return i < d.size() ? d[i] : 0.0; };
  const double k1 = coefficient(0), k2 = coefficient(1), p1 = coefficient(2), p2 = coefficient(3);
  const double k3 = coefficient(4), k4 = coefficient(5), k5 = coefficient(6), k6 = coefficient(7);
  const double x = n.x(), y = n.y(), r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const double radial = (1 + k1 * r2 + k2 * r4 + k3 * r6) / (1 + k4 * r2 + k5 * r4 + k6 * r6);
  return {x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x), y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y};
}

Eigen::Vector2d projectToPixel(const CameraModel& camera, const Eigen::Vector3d& p) {
  const Eigen::Vector2d d = distortNormalized(camera, {p.x() / p.z(), p.y() / p.z()});
  return {camera.fx * d.x() + camera.cx, camera.fy * d.y() + camera.cy};
}

Eigen::Vector2d project(const CameraModel& camera, const Eigen::Isometry3d& cam_T_obj, const Eigen::Vector3d& point) {
  return projectToPixel(camera, cam_T_obj * point);
}

Eigen::Vector2d undistortPixel(const CameraModel& camera, const Eigen::Vector2d& pixel) {
  if (!camera.hasDistortion()) return pixel;
  const Eigen::Vector2d distorted((pixel.x() - camera.cx) / camera.fx, (pixel.y() - camera.cy) / camera.fy);
  // Newton on distort(n) = distorted, with a numeric Jacobian: converges in a few
  // steps inside the calibrated field, where fixed-point iteration can stall.
  Eigen::Vector2d n = distorted;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector2d error = distortNormalized(camera, n) - distorted;
    if (error.norm() < 1e-12) break;
    constexpr double h = 1e-7;
    Eigen::Matrix2d jacobian;
    jacobian.col(0) = (distortNormalized(camera, n + Eigen::Vector2d(h, 0)) - distortNormalized(camera, n)) / h;
    jacobian.col(1) = (distortNormalized(camera, n + Eigen::Vector2d(0, h)) - distortNormalized(camera, n)) / h;
    n -= jacobian.inverse() * error;
  }
  return {camera.fx * n.x() + camera.cx, camera.fy * n.y() + camera.cy};
}

Eigen::Vector3d unprojectPinhole(const CameraModel& camera, const Eigen::Vector2d& pixel, double z) {
  return {(pixel.x() - camera.cx) / camera.fx * z, (pixel.y() - camera.cy) / camera.fy * z, z};
}

}  // namespace sensable::geometry

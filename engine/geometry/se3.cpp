#include "engine/geometry/se3.h"

#include <cmath>
#include <string>

#include "engine/core/error.h"

namespace sensable::geometry {
namespace {

// The SO(3) left Jacobian V (translation = V v) and its inverse, with series near 0.
Eigen::Matrix3d leftJacobian(const Eigen::Vector3d& w) {
  const double theta = w.norm();
  const Eigen::Matrix3d W = skew(w);
  if (theta < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * W + W * W / 6.0;
  const double t2 = theta * theta;
  return Eigen::Matrix3d::Identity() + (1 - std::cos(theta)) / t2 * W + (theta - std::sin(theta)) / (t2 * theta) * W * W;
}

Eigen::Matrix3d leftJacobianInverse(const Eigen::Vector3d& w) {
  const double theta = w.norm();
  const Eigen::Matrix3d W = skew(w);
  if (theta < 1e-6) return Eigen::Matrix3d::Identity() - 0.5 * W + W * W / 12.0;
  const double half = theta / 2;
  const double coefficient = (1 - half * std::cos(half) / std::sin(half)) / (theta * theta);
  return Eigen::Matrix3d::Identity() - 0.5 * W + coefficient * W * W;
}

}  // namespace

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

Eigen::Isometry3d expSE3(const Vector6d& twist) {
  const Eigen::Vector3d v = twist.head<3>(), w = twist.tail<3>();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const double theta = w.norm();
  t.linear() = theta < 1e-12 ? Eigen::Matrix3d(Eigen::Matrix3d::Identity() + skew(w))
                             : Eigen::AngleAxisd(theta, w / theta).toRotationMatrix();
  t.translation() = leftJacobian(w) * v;
  return t;
}

Vector6d logSE3(const Eigen::Isometry3d& motion) {
  const Eigen::AngleAxisd aa(motion.linear());
  Eigen::Vector3d w = aa.axis() * aa.angle();
  if (!w.allFinite()) w.setZero();
  Vector6d out;
  out.head<3>() = leftJacobianInverse(w) * motion.translation();
  out.tail<3>() = w;
  return out;
}

Matrix6d adjoint(const Eigen::Isometry3d& motion) {
  const Eigen::Matrix3d r = motion.linear();
  Matrix6d a = Matrix6d::Zero();
  a.topLeftCorner<3, 3>() = r;
  a.topRightCorner<3, 3>() = skew(motion.translation()) * r;
  a.bottomRightCorner<3, 3>() = r;
  return a;
}

void validatePose(const Eigen::Isometry3d& pose, const std::string& source, double tolerance) {
  if (!pose.matrix().allFinite()) throw InputError(source, "pose", "holds a non-finite value");
  const Eigen::Matrix3d r = pose.linear();
  const double off = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > tolerance || std::abs(r.determinant() - 1) > tolerance)
    throw InputError(source, "rotation", "is not a rotation: orthonormal with determinant +1 is needed (|R'R - I| = " +
                                             std::to_string(off) + ", det " + std::to_string(r.determinant()) + ")");
}

}  // namespace sensable::geometry

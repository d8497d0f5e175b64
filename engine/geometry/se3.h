#pragma once
// Rigid motions: the exponential and logarithm maps of SE(3) and the adjoint, with
// twists ordered (v, w): translational part first, as the thesis orders its six
// generators (three translations, then three rotations).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>

namespace sensable::geometry {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

Eigen::Matrix3d skew(const Eigen::Vector3d& w);
// The motion exp(sum xi_i G_i).
Eigen::Isometry3d expSE3(const Vector6d& twist);
// Its inverse, for rotations of less than pi.
Vector6d logSE3(const Eigen::Isometry3d& motion);
// Refuses a pose that holds non-finite values or whose rotation is not a rotation
// (orthonormal with determinant +1, each within `tolerance`), naming `source`.
void validatePose(const Eigen::Isometry3d& pose, const std::string& source, double tolerance = 1e-6);

// Ad(T): T exp(xi) T^-1 = exp(Ad(T) xi).
Matrix6d adjoint(const Eigen::Isometry3d& motion);

}  // namespace sensable::geometry

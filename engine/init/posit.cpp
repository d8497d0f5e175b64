#include "engine/init/posit.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <Eigen/SVD>

#include <cmath>
#include <vector>

#include "engine/core/error.h"
#include "engine/geometry/se3.h"

namespace sensable::init {
namespace {

double rmsReprojection(std::span<const Eigen::Vector3d> object, std::span<const Eigen::Vector2d> pixels,
                       const geometry::CameraModel& c, const Eigen::Isometry3d& pose) {
  double sum = 0;
  for (std::size_t i = 0; i < object.size(); ++i) {
    const Eigen::Vector3d p = pose * object[i];
    const Eigen::Vector2d projected(c.fx * p.x() / p.z() + c.cx, c.fy * p.y() / p.z() + c.cy);
    sum += (projected - pixels[i]).squaredNorm();
  }
  return std::sqrt(sum / double(object.size()));
}

// The nearest rotation to the rows i, j, k.
Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d r = svd.matrixU() * svd.matrixV().transpose();
  if (r.determinant() < 0) {
    Eigen::Matrix3d u = svd.matrixU();
    u.col(2) *= -1;
    r = u * svd.matrixV().transpose();
  }
  return r;
}

PoseEstimate refused(const std::string& why) {
  PoseEstimate e;
  e.why = why;
  return e;
}

}  // namespace

PoseEstimate posit(std::span<const Eigen::Vector3d> object, std::span<const Eigen::Vector2d> pixels, const geometry::CameraModel& c,
                   const PositOptions& o) {
  if (object.size() != pixels.size()) return refused("the point lists differ in length");
  if (object.size() < 4) return refused("POSIT needs at least 4 correspondences, got " + std::to_string(object.size()));
  if (!(c.fx > 0 && c.fy > 0)) return refused("the camera's focal lengths must be positive");
  for (std::size_t i = 0; i < object.size(); ++i)
    if (!object[i].allFinite() || !pixels[i].allFinite()) return refused("a point is not finite");
  // Object vectors from the reference point M0, and their pseudo-inverse.
  const std::size_t n = object.size() - 1;
  Eigen::MatrixXd a(n, 3);
  for (std::size_t i = 0; i < n; ++i) a.row(Eigen::Index(i)) = (object[i + 1] - object[0]).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::Vector3d sigma = svd.singularValues();
  if (!(sigma(2) > o.min_spread * sigma(0)))
    return refused(sigma(1) > o.min_spread * sigma(0) ? "the points are coplanar; POSIT needs them spread in depth"
                                                     : "the points are collinear or coincide");
  const Eigen::MatrixXd b = svd.solve(Eigen::MatrixXd::Identity(Eigen::Index(n), Eigen::Index(n)));  // 3 x n
  // Image coordinates normalised per axis by its own focal length: the thesis's
  // correction for fx != fy, after which POSIT runs with a unit focal length.
  std::vector<double> x(object.size()), y(object.size()), epsilon(n, 0.0);
  for (std::size_t i = 0; i < object.size(); ++i) x[i] = (pixels[i].x() - c.cx) / c.fx, y[i] = (pixels[i].y() - c.cy) / c.fy;
  Eigen::Vector3d i_row, j_row, k_row;
  double z0 = 0;
  PoseEstimate e;
  for (e.iterations = 1; e.iterations <= o.max_iterations; ++e.iterations) {
    Eigen::VectorXd xs(n), ys(n);
    for (std::size_t k = 0; k < n; ++k) xs(Eigen::Index(k)) = x[k + 1] * (1 + epsilon[k]) - x[0], ys(Eigen::Index(k)) = y[k + 1] * (1 + epsilon[k]) - y[0];
    const Eigen::Vector3d big_i = b * xs, big_j = b * ys;
    const double s1 = big_i.norm(), s2 = big_j.norm();
    if (!(s1 > 0 && s2 > 0)) return refused("the image points coincide");
    i_row = big_i / s1, j_row = big_j / s2;
    k_row = i_row.cross(j_row).normalized();
    z0 = 2 / (s1 + s2);  // the scale s = f / Z0 with f = 1, averaged over both axes
    double change = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double next = (object[k + 1] - object[0]).dot(k_row) / z0;
      change = std::max(change, std::abs(next - epsilon[k]));
      epsilon[k] = next;
    }
    if (change < o.tolerance) break;
  }
  if (!(z0 > 0) || !std::isfinite(z0)) return refused("the solution puts the object behind the camera");
  Eigen::Matrix3d rows;
  rows.row(0) = i_row.transpose(), rows.row(1) = j_row.transpose(), rows.row(2) = k_row.transpose();
  e.cam_T_obj.linear() = nearestRotation(rows);
  e.cam_T_obj.translation() = Eigen::Vector3d(x[0] * z0, y[0] * z0, z0) - e.cam_T_obj.linear() * object[0];
  if (o.refine) {
    std::vector<cv::Point3d> object_cv;
    std::vector<cv::Point2d> pixels_cv;
    for (std::size_t i = 0; i < object.size(); ++i)
      object_cv.emplace_back(object[i].x(), object[i].y(), object[i].z()), pixels_cv.emplace_back(pixels[i].x(), pixels[i].y());
    const cv::Mat k = (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
    cv::Mat rotation, rvec, tvec;
    cv::eigen2cv(Eigen::Matrix3d(e.cam_T_obj.linear()), rotation);
    cv::Rodrigues(rotation, rvec);
    cv::eigen2cv(Eigen::Vector3d(e.cam_T_obj.translation()), tvec);
    cv::solvePnPRefineLM(object_cv, pixels_cv, k, cv::noArray(), rvec, tvec);
    cv::Rodrigues(rvec, rotation);
    Eigen::Matrix3d r;
    Eigen::Vector3d t;
    cv::cv2eigen(rotation, r);
    cv::cv2eigen(tvec, t);
    if (r.allFinite() && t.allFinite()) e.cam_T_obj.linear() = r, e.cam_T_obj.translation() = t;
  }
  for (const Eigen::Vector3d& p : object)
    if (!((e.cam_T_obj * p).z() > 0)) return refused("the solution puts part of the object behind the camera");
  e.rms_px = rmsReprojection(object, pixels, c, e.cam_T_obj);
  e.ok = true;
  return e;
}

Eigen::Isometry3d averagePoses(std::span<const Eigen::Isometry3d> poses, int max_iterations) {
  if (poses.empty()) throw InputError("pose average", "poses", "none given");
  Eigen::Isometry3d mean = poses[0];
  for (int it = 0; it < max_iterations; ++it) {
    geometry::Vector6d step = geometry::Vector6d::Zero();
    for (const Eigen::Isometry3d& p : poses) step += geometry::logSE3(mean.inverse() * p);
    step /= double(poses.size());
    mean = mean * geometry::expSE3(step);
    if (step.norm() < 1e-12) break;
  }
  return mean;
}

}  // namespace sensable::init

// The camera projection must agree with OpenCV's, which every calibration tool uses.
#include <catch2/catch.hpp>
#include <opencv2/calib3d.hpp>

#include <random>

#include "engine/geometry/projection.h"
#include "engine/geometry/se3.h"

using namespace sensable;

namespace {

Eigen::Isometry3d randomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-0.6, 0.6), offset(-0.3, 0.3), depth(0.5, 3.0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitX()) *
                   Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()))
                      .toRotationMatrix();
  pose.translation() = Eigen::Vector3d(offset(rng), offset(rng), depth(rng));
  return pose;
}

}  // namespace

TEST_CASE("projection matches cv::projectPoints for every distortion model", "[geometry]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coordinate(-0.25, 0.25);
  for (const auto& distortion : {std::vector<double>{}, std::vector<double>{-0.28, 0.09, 0.0012, -0.0007},
                                 std::vector<double>{-0.31, 0.12, 0.001, 0.0005, -0.02},
                                 std::vector<double>{0.2, -0.1, 0.0, 0.001, 0.01, 0.25, -0.05, 0.02}}) {
    const geometry::CameraModel camera{640, 480, 600.5, 598.2, 319.7, 241.3, distortion};
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Isometry3d pose = randomPose(rng);
      std::vector<cv::Point3d> points;
      for (int i = 0; i < 50; ++i) points.emplace_back(coordinate(rng), coordinate(rng), coordinate(rng));
      const Eigen::AngleAxisd aa(pose.linear());
      const cv::Vec3d rvec(aa.axis().x() * aa.angle(), aa.axis().y() * aa.angle(), aa.axis().z() * aa.angle());
      const cv::Vec3d tvec(pose.translation().x(), pose.translation().y(), pose.translation().z());
      const cv::Matx33d k(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
      std::vector<cv::Point2d> expected;
      cv::projectPoints(points, rvec, tvec, k, distortion, expected);
      double worst = 0;
      for (std::size_t i = 0; i < points.size(); ++i) {
        const Eigen::Vector2d got = geometry::project(camera, pose, {points[i].x, points[i].y, points[i].z});
        worst = std::max(worst, (got - Eigen::Vector2d(expected[i].x, expected[i].y)).norm());
      }
      INFO(distortion.size() << " coefficients, trial " << trial);
      CHECK(worst < 0.01);
    }
  }
}

TEST_CASE("pinhole unprojection inverts the projection", "[geometry]") {
  const geometry::CameraModel camera{640, 480, 600, 590, 320.5, 239.5, {}};
  const Eigen::Vector3d p(0.12, -0.07, 1.3);
  const Eigen::Vector3d back = geometry::unprojectPinhole(camera, geometry::projectToPixel(camera, p), p.z());
  CHECK((back - p).norm() < 1e-12);
}

TEST_CASE("SE(3) exponential and logarithm invert each other; the adjoint moves twists", "[geometry]") {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 1);
  for (const double scale : {1e-9, 1e-4, 0.3, 2.5}) {
    for (int trial = 0; trial < 30; ++trial) {
      geometry::Vector6d xi;
      for (int i = 0; i < 6; ++i) xi[i] = scale * n(rng);
      if (xi.tail<3>().norm() > 3.0) xi.tail<3>() *= 3.0 / xi.tail<3>().norm();  // below pi
      const Eigen::Isometry3d t = geometry::expSE3(xi);
      INFO("scale " << scale);
      CHECK((t.linear() * t.linear().transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
      CHECK((geometry::logSE3(t) - xi).norm() < 1e-9 * std::max(1.0, xi.norm()));
      const Eigen::Isometry3d g = randomPose(rng);
      const Eigen::Isometry3d lhs = g * t * g.inverse(), rhs = geometry::expSE3(geometry::adjoint(g) * xi);
      CHECK((lhs.matrix() - rhs.matrix()).norm() < 1e-9);
    }
  }
  // exp of a pure translation is that translation; of a rotation about z, that rotation.
  geometry::Vector6d shift;
  shift << 1, 2, 3, 0, 0, 0;
  CHECK((geometry::expSE3(shift).translation() - Eigen::Vector3d(1, 2, 3)).norm() < 1e-15);
  geometry::Vector6d turn;
  turn << 0, 0, 0, 0, 0, M_PI / 2;
  CHECK((geometry::expSE3(turn).linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm() < 1e-12);
}

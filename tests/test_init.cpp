// Pose from correspondences (POSIT with unequal focal lengths, then LM) and the SE(3)
// pose average used to smooth initialisations.
#include <catch2/catch.hpp>

#include <random>

#include "engine/core/error.h"
#include "engine/eval/pose_metrics.h"
#include "engine/geometry/se3.h"
#include "engine/init/posit.h"

using namespace sensable;

namespace {

const geometry::CameraModel kCamera{640, 480, 600, 660, 318.5, 242.5, {}};  // fx != fy on purpose

Eigen::Isometry3d truePose() {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = (Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitX())).toRotationMatrix();
  p.translation() = Eigen::Vector3d(0.03, -0.02, 0.5);
  return p;
}

// Points in a 10 cm box and their pixels at the true pose, with Gaussian pixel noise.
void correspondences(std::mt19937& rng, int count, double noise_px, std::vector<Eigen::Vector3d>& object,
                     std::vector<Eigen::Vector2d>& pixels) {
  std::uniform_real_distribution<double> coordinate(-0.05, 0.05);
  std::normal_distribution<double> noise(0, noise_px);
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d m(coordinate(rng), coordinate(rng), coordinate(rng));
    const Eigen::Vector3d p = truePose() * m;
    object.push_back(m);
    pixels.emplace_back(kCamera.fx * p.x() / p.z() + kCamera.cx + noise(rng), kCamera.fy * p.y() / p.z() + kCamera.cy + noise(rng));
  }
}

}  // namespace

TEST_CASE("POSIT recovers a pose from non-coplanar correspondences, with unequal focal lengths", "[init]") {
  std::mt19937 rng(5);
  std::vector<Eigen::Vector3d> object;
  std::vector<Eigen::Vector2d> pixels;
  correspondences(rng, 12, 0, object, pixels);
  init::PositOptions plain;
  plain.refine = false;
  const init::PoseEstimate exact = init::posit(object, pixels, kCamera, plain);
  REQUIRE(exact.ok);
  INFO("POSIT alone: " << exact.iterations << " iterations, " << exact.rms_px << " px");
  CHECK(1000 * eval::translationError(exact.cam_T_obj, truePose()) < 0.01);  // noise free: POSIT converges to the true pose
  CHECK(eval::rotationErrorDeg(exact.cam_T_obj, truePose()) < 0.01);
  CHECK(exact.rms_px < 0.01);

  // Half a pixel of noise: POSIT then Levenberg-Marquardt.
  object.clear(), pixels.clear();
  correspondences(rng, 40, 0.5, object, pixels);
  const init::PoseEstimate noisy = init::posit(object, pixels, kCamera);
  REQUIRE(noisy.ok);
  INFO("with noise: " << noisy.rms_px << " px RMS");
  CHECK(1000 * eval::translationError(noisy.cam_T_obj, truePose()) < 2);
  CHECK(eval::rotationErrorDeg(noisy.cam_T_obj, truePose()) < 0.5);
  CHECK(noisy.rms_px < 0.8);
  init::PositOptions unrefined = plain;
  const init::PoseEstimate rough = init::posit(object, pixels, kCamera, unrefined);
  REQUIRE(rough.ok);
  CHECK(rough.rms_px >= noisy.rms_px - 1e-9);  // the refinement can only lower the error it minimises
}

TEST_CASE("POSIT refuses too few, coplanar and collinear points with a reason", "[init]") {
  std::mt19937 rng(6);
  std::vector<Eigen::Vector3d> object;
  std::vector<Eigen::Vector2d> pixels;
  correspondences(rng, 3, 0, object, pixels);
  CHECK_THAT(init::posit(object, pixels, kCamera).why, Catch::Contains("at least 4 correspondences, got 3"));
  std::vector<Eigen::Vector3d> flat{{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0.1, 0.1, 0}, {0.05, 0.02, 0}};
  std::vector<Eigen::Vector2d> flat_pixels;
  for (const auto& m : flat) {
    const Eigen::Vector3d p = truePose() * m;
    flat_pixels.emplace_back(kCamera.fx * p.x() / p.z() + kCamera.cx, kCamera.fy * p.y() / p.z() + kCamera.cy);
  }
  const init::PoseEstimate coplanar = init::posit(flat, flat_pixels, kCamera);
  CHECK(!coplanar.ok);
  CHECK_THAT(coplanar.why, Catch::Contains("coplanar"));
  std::vector<Eigen::Vector3d> line{{0, 0, 0}, {0.1, 0, 0}, {0.2, 0, 0}, {0.3, 0, 0}};
  CHECK_THAT(init::posit(line, std::vector<Eigen::Vector2d>(flat_pixels.begin(), flat_pixels.begin() + 4), kCamera).why,
             Catch::Contains("collinear"));
  pixels.push_back({std::nan(""), 0});
  object.push_back({0, 0, 0});
  CHECK_THAT(init::posit(object, pixels, kCamera).why, Catch::Contains("not finite"));
}

TEST_CASE("the SE(3) average of poses spread symmetrically about one is that pose", "[init]") {
  std::mt19937 rng(7);
  std::normal_distribution<double> small(0, 0.02);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < 6; ++i) {
    geometry::Vector6d twist;
    for (int k = 0; k < 6; ++k) twist(k) = small(rng);
    poses.push_back(truePose() * geometry::expSE3(twist));
    poses.push_back(truePose() * geometry::expSE3(-twist));
  }
  const Eigen::Isometry3d mean = init::averagePoses(poses);
  CHECK(1000 * eval::translationError(mean, truePose()) < 0.05);
  CHECK(eval::rotationErrorDeg(mean, truePose()) < 0.01);
  CHECK(eval::translationError(init::averagePoses(std::vector<Eigen::Isometry3d>{truePose()}), truePose()) < 1e-12);
  CHECK_THROWS_AS(init::averagePoses(std::vector<Eigen::Isometry3d>{}), InputError);
}

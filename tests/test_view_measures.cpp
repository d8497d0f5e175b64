// The thesis's view measures against values worked out by hand (eqs. 7.3, 8.4-8.8).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "engine/core/error.h"
#include "engine/geometry/camera.h"
#include "engine/visibility/view_measures.h"

using namespace sensable;
using namespace sensable::visibility;

namespace {

constexpr double kDeg = EIGEN_PI / 180.0;

Eigen::Isometry3d headAt(double x, double y, double z, double yaw) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(x, y, z);
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return pose;
}

}  // namespace

TEST_CASE("Head angles centre the target: yaw to the left is positive, pitch up is positive", "[visibility]") {
  const Eigen::Isometry3d head = headAt(0, 0, 1.4, 0);
  HeadAngles a = headAnglesTo(head, {2, 2, 1.4});
  CHECK(a.yaw == Approx(45 * kDeg));
  CHECK(a.pitch == Approx(0).margin(1e-12));
  a = headAnglesTo(head, {1, 0, 0.4});
  CHECK(a.yaw == Approx(0).margin(1e-12));
  CHECK(a.pitch == Approx(-45 * kDeg));
  a = headAnglesTo(head, {3, -std::sqrt(3.0), 1.4 + std::sqrt(12.0) * std::tan(30 * kDeg)});
  CHECK(a.yaw == Approx(-30 * kDeg));
  CHECK(a.pitch == Approx(30 * kDeg));
  // Behind the head: the yaw goes past 90 degrees instead of mirroring to the front.
  CHECK(headAnglesTo(head, {-1, 0, 1.4}).yaw == Approx(EIGEN_PI));
  // The head's own yaw is taken off: a head turned 90 degrees left sees +y ahead.
  a = headAnglesTo(headAt(1, 1, 1.4, 90 * kDeg), {1, 4, 1.4});
  CHECK(a.yaw == Approx(0).margin(1e-12));
  a = headAnglesTo(head, {0, 0, 1.4});
  CHECK(a.yaw == 0);
  CHECK(a.pitch == 0);
}

TEST_CASE("Fields of view: the Flea2 with a 4.8 mm lens, and calibrated intrinsics", "[visibility]") {
  const FieldOfView flea = fieldOfViewFromSensor(4.8, 3.6, 4.8);
  CHECK(flea.horizontal / kDeg == Approx(53.1301).epsilon(1e-5));
  CHECK(flea.vertical / kDeg == Approx(41.1121).epsilon(1e-5));
  geometry::CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  camera.fx = camera.fy = 600;
  camera.cx = 320;
  camera.cy = 240;
  CHECK(fieldOfView(camera).horizontal / kDeg == Approx(56.14497).epsilon(1e-6));
  camera.cx = 300;  // off centre: atan(300/600) + atan(340/600)
  CHECK(fieldOfView(camera).horizontal / kDeg == Approx(56.10383).epsilon(1e-6));
  camera.fx = 0;
  CHECK_THROWS_WITH(fieldOfView(camera), Catch::Contains("camera: intrinsics: a field of view needs"));
  camera.fx = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(fieldOfView(camera), InputError);
}

TEST_CASE("Eq. 8.8: zero inside the limit, an exponential rise to c at the border of the view, c beyond", "[visibility]") {
  const FieldOfView fov = fieldOfViewFromSensor(4.8, 3.6, 4.8);
  const double limit = 45 * kDeg;
  CHECK(jointVisibilityCost(44.9 * kDeg, limit, fov.horizontal, 10) == 0);
  CHECK(jointVisibilityCost(-44.9 * kDeg, limit, fov.horizontal, 10) == 0);
  // k = 2 ln 11 / 0.927295 rad = 5.171806; 10 degrees past the limit: e^(k 0.174533) - 1.
  CHECK(jointVisibilityCost(55 * kDeg, limit, fov.horizontal, 10) == Approx(1.4661306).epsilon(1e-6));
  CHECK(jointVisibilityCost(-55 * kDeg, limit, fov.horizontal, 10) == Approx(1.4661306).epsilon(1e-6));
  CHECK(jointVisibilityCost(limit + fov.horizontal / 2, limit, fov.horizontal, 10) == Approx(10));
  CHECK(jointVisibilityCost(100 * kDeg, limit, fov.horizontal, 10) == 10);
  CHECK(jointVisibilityCost(std::numeric_limits<double>::quiet_NaN(), limit, fov.horizontal, 10) == 10);
  // Continuous and rising between the limit and the border.
  double last = 0;
  for (double deg = 45; deg <= 71.5; deg += 0.5) {
    const double cost = jointVisibilityCost(deg * kDeg, limit, fov.horizontal, 10);
    CHECK(cost >= last);
    CHECK(cost - last < 0.6);
    last = cost;
  }
}

TEST_CASE("Eq. 8.7: the larger of the yaw and pitch costs, with the coupled pitch limit as an option", "[visibility]") {
  VisibilityCostOptions options;
  CHECK(visibilityCost({30 * kDeg, 20 * kDeg}, options) == 0);
  CHECK(visibilityCost({55 * kDeg, 0}, options) == Approx(1.4661306).epsilon(1e-6));
  CHECK(visibilityCost({0, 60 * kDeg}, options) == 10);  // 28 + 41.11 / 2 = 48.6 degrees is the border
  CHECK(visibilityCost({std::numeric_limits<double>::infinity(), 0}, options) == 10);
  // At yaw 40 degrees the coupled limit is 45 - 0.5952 * 40 = 21.192 degrees.
  CHECK(visibilityCost({40 * kDeg, 25 * kDeg}, options) == 0);
  options.limits.coupled_pitch = true;
  CHECK(options.limits.pitchLimit(40 * kDeg) / kDeg == Approx(21.192));
  CHECK(options.limits.pitchLimit(10 * kDeg) / kDeg == Approx(28));  // the fixed limit binds first
  CHECK(options.limits.pitchLimit(80 * kDeg) / kDeg == Approx(45 - 0.5952 * 45));  // the yaw the head can be set to
  // e^(k_v (25 - 21.192) deg) - 1, k_v = 2 ln 11 / 0.717538 rad.
  CHECK(visibilityCost({40 * kDeg, 25 * kDeg}, options) == Approx(0.5592567).epsilon(1e-6));
}

TEST_CASE("Eq. 7.3: perceptive capability from the unoccluded fraction and the servo distance", "[visibility]") {
  PerceptiveCapabilityOptions options;  // w 0.5 / 0.5, d_opt 0.5 m
  CHECK(perceptiveCapability(0.8, 0.7, options) == Approx(0.4 + 0.5 * std::exp(-0.02)));
  CHECK(perceptiveCapability(1, 0.5, options) == Approx(1));
  CHECK(perceptiveCapability(0, 10, options) == Approx(0).margin(1e-12));
  CHECK(perceptiveCapability(1.5, 0.5, options) == Approx(1));  // fractions are clamped
  CHECK(perceptiveCapability(std::numeric_limits<double>::quiet_NaN(), 0.5, options) == 0);
  options.distance_scale = 0.1;  // 0.2 m off is two scales: e^-2
  CHECK(perceptiveCapability(0, 0.7, options) == Approx(0.5 * std::exp(-2.0)));
  options.distance_scale = 0;
  CHECK_THROWS_WITH(perceptiveCapability(1, 1, options), Catch::Contains("distance_scale"));
  options.distance_scale = 1;
  options.w_distance = -1;
  CHECK_THROWS_WITH(perceptiveCapability(1, 1, options), Catch::Contains("weights"));
}

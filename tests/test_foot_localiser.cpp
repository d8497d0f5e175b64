// Foot localisation from a late tracked landmark (robots/foot_localiser.h): the delay
// recovered from the sway's peaks and troughs, and the foot from the kinematics of
// the frame's capture time.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "engine/core/error.h"
#include "robots/foot_localiser.h"

using namespace sensable;
using namespace sensable::robots;

namespace {

// The camera's sideways sway over the stance feet: one period every two 0.7 s steps,
// 3 cm each way, with a slower drift of the walk on it.
double sway(double t) { return 0.03 * std::sin(2 * M_PI * t / 1.4 + 0.3) + 0.02 * t; }

}  // namespace

TEST_CASE("foot localiser: known delays of 100 to 300 ms are recovered within one control period", "[robots][localisation]") {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.0005);  // half a millimetre of tracking noise
  for (const double delay : {0.1, 0.15, 0.2, 0.25, 0.3}) {
    std::vector<SwaySample> kinematic, vision;
    for (int i = 0; i <= 1000; ++i) kinematic.push_back({i * 0.01, sway(i * 0.01)});  // 100 Hz, 10 s
    // 30 Hz frames; each one's pose arrives `delay` after its capture.
    for (int k = 0; k * (1.0 / 30) < 10 - delay; ++k) {
      const double captured = k / 30.0;
      vision.push_back({captured + delay, sway(captured) + noise(rng)});
    }
    const auto found = swayDelay(kinematic, vision, 0.5);
    REQUIRE(found);
    INFO("delay " << delay << " s, found " << *found);
    CHECK(std::abs(*found - delay) < 0.01);
  }
  CHECK_FALSE(swayDelay({}, {{0, 0}, {1, 1}}, 0.5));
}

TEST_CASE("foot localiser: the foot from the landmark and the kinematics of the capture time", "[robots][localisation]") {
  FootLocaliser localiser({2.0, 0.45, 0.2});
  // The camera sways sideways over a foot at the map's origin; the landmark is 2 m ahead.
  auto cam_T_foot = [](double t) {
    Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
    m.translation() = Eigen::Vector3d(sway(t), 1.4, 0.3);
    return m;
  };
  for (int i = 0; i <= 300; ++i) localiser.addKinematics(i * 0.01, cam_T_foot(i * 0.01));
  Eigen::Isometry3d map_T_object = Eigen::Isometry3d::Identity();
  map_T_object.translation() = Eigen::Vector3d(2, 0, 0);
  const Eigen::Isometry3d map_T_foot = Eigen::Isometry3d::Identity();
  // A frame captured at 2.5 s, its pose arriving at 2.7 s.
  const Eigen::Isometry3d cam_T_obj = cam_T_foot(2.5) * map_T_foot.inverse() * map_T_object;
  const auto found = localiser.localise(2.7, map_T_object, cam_T_obj, 0.8);
  REQUIRE(found);
  CHECK(found->map_T_foot.translation().norm() < 1e-9);
  // The same pose taken as current is off by the sway between 2.5 and 2.7 s.
  localiser.setDelay(0);
  CHECK(localiser.localise(2.7, map_T_object, cam_T_obj, 0.8)->map_T_foot.translation().norm() > 0.01);
  // Too little confidence, or a capture time out of the history: no estimate.
  localiser.setDelay(0.2);
  CHECK_FALSE(localiser.localise(2.7, map_T_object, cam_T_obj, 0.3));
  CHECK_FALSE(localiser.localise(5.0, map_T_object, cam_T_obj, 0.8));
  CHECK_THROWS_WITH(localiser.addKinematics(1.0, cam_T_foot(1.0)), Catch::Contains("times must increase"));
  // A landing between the samples round the capture time: which foot is unknown there.
  localiser.addKinematics(3.01, cam_T_foot(3.01), 1);
  localiser.addKinematics(3.02, cam_T_foot(3.02), 1);
  localiser.setDelay(0.005);
  CHECK_FALSE(localiser.localise(3.01, map_T_object, cam_T_obj, 0.8));  // captured at 3.005
  const auto after_landing = localiser.localise(3.02, map_T_object, cam_T_obj, 0.8);  // captured at 3.015
  REQUIRE(after_landing);
  CHECK(after_landing->foot == 1);
  CHECK_THROWS_WITH(FootLocaliser({1.0, 0.45, 1.5}), Catch::Contains("delay: must be in [0, history)"));
}

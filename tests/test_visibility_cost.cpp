// The footstep planner's visibility cost term (thesis §8.2) against hand-computed values.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/core/error.h"
#include "engine/maps/timed_map.h"
#include "planners/footstep/visibility_cost.h"

using namespace sensable;
using namespace sensable::planners;

namespace {

constexpr double kDeg = M_PI / 180;

// The term reads no map: a flat one serves.
maps::TimedMap flatMap() {
  maps::GridMap floor(0.1, {-5, -5}, 100, 100);
  floor.add(maps::kHeight, 0);
  return maps::TimedMap(std::move(floor), {});
}

// Feet 0.2 m apart about (x, y), both turned to `yaw`.
std::pair<Foothold, Foothold> feet(double x, double y, double yaw) {
  const Eigen::Vector2d side = 0.1 * Eigen::Vector2d(-std::sin(yaw), std::cos(yaw));
  return {Foothold{Foot::Left, {x + side.x(), y + side.y(), yaw}, 0}, Foothold{Foot::Right, {x - side.x(), y - side.y(), yaw}, 0}};
}

}  // namespace

TEST_CASE("visibility cost: nothing inside the head's limits, the exponential beyond, c out of view", "[planner][visibility]") {
  VisibilityCost term(Eigen::Vector3d(3, 0, 0.5));  // 3 m ahead, 0.9 m below the camera: pitch -16.7 degrees
  const maps::TimedMap flat = flatMap();
  const maps::MapAtTime map = flat.at(0);
  auto [left, right] = feet(0, 0, 0);
  CHECK(term.cost(left, right, map) == 0);
  // Turned 60 degrees: 15 beyond the 45 degree yaw limit. k = 2 ln(11) / 53.13 degrees,
  // so exp(k * 15 degrees) - 1 = 2.873.
  std::tie(left, right) = feet(0, 0, 60 * kDeg);
  CHECK(term.cost(left, right, map) == Approx(2.873).epsilon(1e-3));
  // Turned away: out of view.
  std::tie(left, right) = feet(0, 0, 180 * kDeg);
  CHECK(term.cost(left, right, map) == 10);
  // Standing 0.3 m from it: the head would look 71.6 degrees down, past 28 + 20.6.
  std::tie(left, right) = feet(2.7, 0, 0);
  CHECK(term.cost(left, right, map) == 10);
}

TEST_CASE("visibility cost: the torso takes the feet's mean heading, and the cache forgets a moved target", "[planner][visibility]") {
  VisibilityCost term(Eigen::Vector3d(-3, 0, 0.5));  // behind the origin
  const maps::TimedMap flat = flatMap();
  const maps::MapAtTime map = flat.at(0);
  // Headings 170 and -170 degrees average to 180 (not 0): facing the target.
  const Foothold left{Foot::Left, {0, 0.1, 170 * kDeg}, 0}, right{Foot::Right, {0, -0.1, -170 * kDeg}, 0};
  CHECK(term.cost(left, right, map) == 0);
  CHECK(term.cost(left, right, map) == 0);
  CHECK(term.cachedCosts() == 1);
  term.setTarget(Eigen::Vector3d(3, 0, 0.5));
  CHECK(term.cachedCosts() == 0);
  CHECK(term.cost(left, right, map) == 10);  // now behind the robot
  CHECK_THROWS_WITH(term.setTarget(Eigen::Vector3d(NAN, 0, 0)), Catch::Contains("target: is not finite"));
  VisibilityCostOptions bad;
  bad.camera_height = 0;
  CHECK_THROWS_WITH(VisibilityCost(Eigen::Vector3d::Zero(), bad), Catch::Contains("camera_height: must be positive"));
}

TEST_CASE("visibility cost: a step landing on the treads costs the low cost (thesis §8.4.2)", "[planner][visibility]") {
  VisibilityCostOptions options;
  options.low_cost_regions = {maps::transformed(maps::rectangle(0.45, 0.4), {0.45, 0, 0})};  // the stairs' footprint
  options.low_cost = 0.5;
  VisibilityCost term(Eigen::Vector3d(0.45, 0, 0.2), options);
  const maps::TimedMap flat = flatMap();
  const maps::MapAtTime map = flat.at(0);
  // Standing right before the stairs, the target is far below the head's pitch range.
  const auto [before_left, before_right] = feet(-0.05, 0, 0);
  CHECK(term.cost(before_left, before_right, map) == 10);
  // The same stance with the left foot put on the first tread.
  const Foothold on_tread{Foot::Left, {0.15, 0.1, 0}, 0.15};
  CHECK(term.cost(before_right, on_tread, map) == 0.5);
  options.low_cost = -1;
  CHECK_THROWS_WITH(VisibilityCost(Eigen::Vector3d::Zero(), options), Catch::Contains("low_cost: must be finite and not negative"));
}

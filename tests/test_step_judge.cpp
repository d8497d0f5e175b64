// The walk simulation's own step judge (bench/step_judge.h): dense samples of the
// soles and the swing against the terrain and the exact obstacle outlines.
#include <catch2/catch.hpp>

#include "bench/step_judge.h"
#include "robots/robot_model.h"

using namespace sensable;
using planners::Foothold;

namespace {

const robots::RobotModel& hrp2() {
  static const robots::RobotModel robot = robots::loadRobot(std::string(SENSABLE_SOURCE_DIR) + "/robots/hrp2.yaml");
  return robot;
}

// A 3 x 2 m floor at 1 cm, heights zero.
maps::GridMap floor() {
  maps::GridMap m(0.01, {0, 0}, 200, 300);
  m.add(maps::kHeight, 0.0f);
  m.add(maps::kOccupancy, 0.0f);
  return m;
}

// Feet together at x = 1 m, the right foot swinging 30 cm forward to `landing_x`.
struct Feet {
  Foothold stance{robots::Foot::Left, {1.0, 1.095, 0}, 0};
  Foothold from{robots::Foot::Right, {1.0, 0.905, 0}, 0};
  maps::Pose2 landing(double x) const { return {x, 0.905, 0}; }
};

}  // namespace

TEST_CASE("the step judge passes a plain step and finds where the sole rests", "[walk][judge]") {
  const Feet f;
  const bench::JudgedStep j = bench::judgeStep(hrp2(), floor(), {}, f.stance, f.from, f.landing(1.3));
  CHECK(j.fault.empty());
  CHECK(j.z == 0);
  CHECK(j.duration == Approx(hrp2().step_duration + hrp2().slow_per_metre * (0.3 - hrp2().nominal_step_length)));
}

TEST_CASE("the step judge sees a keep-out sliver narrower than a cell under the sole", "[walk][judge]") {
  const Feet f;
  // 4 mm wide, across the landing sole's heel; it covers no cell centre.
  const maps::Obstacle sliver = maps::Obstacle::box("sliver", 0.002, 0.05, 0.01, {1.2125, 0.905, 0});
  CHECK(bench::judgeStep(hrp2(), floor(), {sliver}, f.stance, f.from, f.landing(1.3)).fault == "on an obstacle");
  CHECK(bench::judgeStep(hrp2(), floor(), {sliver}, f.stance, f.from, f.landing(1.35)).fault.empty());  // the sole starts past it
}

TEST_CASE("the step judge refuses a sole over a step's edge, and steps too high", "[walk][judge]") {
  const Feet f;
  maps::GridMap m = floor();
  m.layer(maps::kHeight).rightCols(300 - 142).setConstant(0.15f);  // a tread from x = 1.42 m
  // The landing sole spans x 1.18 .. 1.42 at 1.3: all floor. At 1.31 its toe is on the tread.
  CHECK(bench::judgeStep(hrp2(), m, {}, f.stance, f.from, f.landing(1.3)).fault.empty());
  CHECK(bench::judgeStep(hrp2(), m, {}, f.stance, f.from, f.landing(1.31)).fault == "on uneven ground");
  m.layer(maps::kHeight).rightCols(300 - 142).setConstant(0.2f);
  CHECK(bench::judgeStep(hrp2(), m, {}, f.stance, f.from, f.landing(1.55)).fault == "step up too high");
}

TEST_CASE("the step judge lets the swing pass over low obstacles only", "[walk][judge]") {
  const Feet f;
  const maps::Obstacle low = maps::Obstacle::box("low", 0.02, 0.02, hrp2().leg_clearance - 0.01, {1.15, 0.905, 0});
  const maps::Obstacle tall = maps::Obstacle::box("tall", 0.02, 0.02, hrp2().leg_clearance + 0.01, {1.15, 0.905, 0});
  // Between the soles (x 0.88 .. 1.12 and 1.18 .. 1.42): under the swing only.
  CHECK(bench::judgeStep(hrp2(), floor(), {low}, f.stance, f.from, f.landing(1.3)).fault.empty());
  CHECK(bench::judgeStep(hrp2(), floor(), {tall}, f.stance, f.from, f.landing(1.3)).fault == "swing leg would hit an obstacle");
}

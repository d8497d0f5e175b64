// The closed loop along a footstep plan (bench/head_camera_walk.h): the head camera,
// its servo and the real tracker keep the stairs while the robot walks up to them,
// and localise the feet from them; hidden behind a wall, the track is lost and the
// feet are reckoned from the plan instead.
#include <cmath>

#include "bench/head_camera_walk.h"
#include "engine/render/scene.h"
#include "planners/footstep/footstep_planner.h"
#include "planners/perception/view_task.h"
#include "robots/robot_model.h"
#include "support/gpu_test.h"

using namespace sensable;

namespace {

render::Scene stairsScene(bool wall) {
  std::string json = R"({"objects": [
    {"name": "stairs", "shape": {"type": "stairs", "steps": 3, "width": 0.8, "rise": 0.15, "run": 0.3},
     "material": {"colour": [0.95, 0.95, 0.95]}},
    {"name": "floor", "tracked": false, "shape": {"type": "plane", "size": [8, 8]}, "pose": {"translation": [0.45, 0, 0]},
     "material": {"colour": [0.55, 0.5, 0.45], "texture": {"type": "noise", "cells": 16, "seed": 3, "metres_per_tile": 1.0,
                  "colour": [1, 1, 1], "colour2": [0.6, 0.6, 0.6]}}})";
  if (wall) json += R"(, {"name": "wall", "shape": {"type": "box", "size": [0.1, 2.0, 2.0]}, "pose": {"translation": [-0.6, 0, 0]}})";
  return render::parseScene(json + "]}", "stairs.json", ".");
}

// Eight plain steps forward, as the planner would time them.
std::vector<planners::PlannedStep> walkForward(const planners::Stance& start, const robots::RobotModel& robot) {
  std::vector<planners::PlannedStep> steps;
  planners::Foothold stance = start.stanceFoot();
  double t = 0;
  for (int i = 0; i < 8; ++i) {
    const robots::Foot swing = robots::other(stance.foot);
    planners::PlannedStep s;
    s.foothold = {swing, stance.pose.compose(robots::StepAction{0.2, robot.stance_width, 0}.forSwing(swing)), 0};
    s.start_time = t, s.duration = robot.step_duration;
    t += s.duration;
    steps.push_back(s);
    stance = s.foothold;
  }
  return steps;
}

}  // namespace

GPU_TEST_CASE("head camera walk: the tracker keeps the stairs and localises the feet; behind a wall it loses them", "[walk][visibility][gpu]") {
  const robots::RobotModel hrp2 = robots::loadRobot(robots::robotFile("hrp2"));
  const planners::Stance start = planners::Stance::standing({-2.8, 0, 0}, hrp2.stance_width);
  const std::vector<planners::PlannedStep> steps = walkForward(start, hrp2);
  planners::ViewTask task;
  task.target = "stairs";
  bench::HeadCameraWalkOptions options;
  options.width = 320, options.height = 240;
  options.landing_sd = 0.03;  // feet land 3 cm off: what dead reckoning accumulates
  options.delay_window = 3;   // two sway periods before the delay is estimated

  const render::Scene open = stairsScene(false);
  const planners::ViewCosts view(test::context(), open, task, hrp2, "stairs.json");
  const bench::HeadCameraWalk seen = bench::walkWithHeadCamera(test::context(), open, view, start, steps, options);
  INFO("open: " << seen.lost_frames << " lost of " << seen.frames.size() << ", foot error " << seen.final_foot_error);
  CHECK(seen.frames.size() == std::size_t(std::lround((8 * hrp2.step_duration + 0.5) * 30)) + 1);
  CHECK(std::abs(seen.estimated_delay - options.vision_delay) < 0.05);
  CHECK(seen.lost_frames == 0);
  CHECK(seen.mean_confidence > 0.5);
  CHECK(seen.final_foot_error < 0.01);  // vision: millimetres, whatever the landings did
  for (const bench::HeadCameraFrame& f : seen.frames) {
    REQUIRE(std::abs(f.head_pitch) <= hrp2.head->limits.pitchLimit(f.head_yaw) + 1e-9);
    REQUIRE_FALSE(f.climbing);
  }

  const render::Scene hidden = stairsScene(true);
  const planners::ViewCosts behind(test::context(), hidden, task, hrp2, "stairs.json");
  const bench::HeadCameraWalk blind = bench::walkWithHeadCamera(test::context(), hidden, behind, start, steps, options);
  INFO("behind the wall: " << blind.lost_frames << " lost, foot error " << blind.final_foot_error);
  CHECK(blind.lost_frames == int(blind.frames.size()));
  CHECK(blind.frames.front().occlusion > 9);
  // Reckoned along the plan, the foot is off by the landings' errors.
  CHECK(blind.final_foot_error > 0.02);
}

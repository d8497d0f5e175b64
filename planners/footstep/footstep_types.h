#pragma once
// What the footstep planner takes and gives: footholds, the robot's stance, the goal
// region and the plan, step by step with timing and swing-leg knots (thesis §6.10).
#include <Eigen/Core>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "engine/maps/planar.h"
#include "robots/robot_model.h"

namespace sensable::planners {

using robots::Foot;

struct Foothold {
  Foot foot = Foot::Left;
  maps::Pose2 pose;  // the sole's centre and heading on the map
  double z = 0;      // height of the ground under it
};

// The torso over two feet (thesis §8.2): at their midpoint, turned to their mean
// heading (the circular mean: 170 and -170 degrees make 180, not 0).
inline maps::Pose2 torsoBetween(const Foothold& a, const Foothold& b) {
  const double yaw = std::atan2(std::sin(a.pose.yaw) + std::sin(b.pose.yaw), std::cos(a.pose.yaw) + std::cos(b.pose.yaw));
  return {(a.pose.x + b.pose.x) / 2, (a.pose.y + b.pose.y) / 2, yaw};
}

// The robot standing on both feet, about to swing `next_swing` at `time`.
struct Stance {
  Foothold left, right;
  Foot next_swing = Foot::Left;
  double time = 0;  // seconds, on the time-parameterised map's clock
  const Foothold& stanceFoot() const { return next_swing == Foot::Left ? right : left; }
  const Foothold& swingFoot() const { return next_swing == Foot::Left ? left : right; }
  // The usual stance: both feet side by side around `centre`.
  static Stance standing(const maps::Pose2& centre, double stance_width, Foot next_swing = Foot::Left);
};

// Reached when the last foothold's centre lies within `tolerance` of `position` (with
// `both_feet`, the midpoint of both feet: standing there, as on a stair's top tread),
// and, if given, its heading within `yaw_tolerance` of `yaw`.
struct Goal {
  Eigen::Vector2d position{0, 0};
  double tolerance = 0.15;
  bool both_feet = false;
  std::optional<double> yaw;
  double yaw_tolerance = 0.35;
  bool reachedBy(const Foothold& last, const Foothold& other) const;
};

struct PlannedStep {
  Foothold foothold;  // where the swing foot lands
  int action = -1;    // index into the robot's action set
  double start_time = 0, duration = 0;
  // Cubic-spline knots of the sole's centre from lift-off to landing; see swing.h.
  std::vector<Eigen::Vector3d> swing_knots;
  bool steps_over = false;  // the swing passes over keep-out cells or raised ground
};

enum class PlanStatus {
  Reached,      // the steps end in the goal region
  Partial,      // the budget ran out: the steps lead to the state nearest the goal
  Unreachable,  // the search space was exhausted without reaching the goal
  Invalid,      // the problem was refused (see reason)
};
const char* name(PlanStatus status);

struct Plan {
  PlanStatus status = PlanStatus::Invalid;
  std::string reason;  // for anything but Reached: why, in words
  std::vector<PlannedStep> steps;
  double cost = 0;
  double suboptimality_bound = 1;  // anytime search: cost <= bound * optimal (1: optimal for the heuristic used)
  double weight = 1;               // the heuristic weight of the last completed search
  long expansions = 0;
  double planning_ms = 0;
  double first_solution_ms = -1;  // when the first plan to the goal was found (-1: none); the rest improved it
  bool reused = false;      // the previous plan was kept unchanged
  int reused_prefix = 0;    // steps of the previous plan seeded into the search
  bool ok() const { return status == PlanStatus::Reached || status == PlanStatus::Partial; }
};

}  // namespace sensable::planners

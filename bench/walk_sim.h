#pragma once
// The closed walking loop of `sensable sim walk` (thesis §4.4-4.6, §6.11): at every
// step cycle the robot executes the first step of its plan, obstacles move (by their
// velocities and the scripted experimenter), and the planner replans within its
// budget from the new stance, reusing the previous plan. Every step is checked
// against the true world at its own times, so a plan made with wrong knowledge (say,
// without velocities) shows up as collisions.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bench/walk_perception.h"
#include "bench/walk_scenario.h"
#include "engine/maps/grid_map.h"
#include "planners/footstep/footstep_types.h"

namespace sensable::gpu {
class Context;
}

namespace sensable::bench {

struct WalkStep {
  double time = 0;                   // when the swing started
  bool waited = false;               // no step: the robot stood through the cycle
  bool escaped = false;              // no safe plan: the step that stays clear longest (FootstepPlanner::escape)
  bool thought = false;              // a partial plan among movers: stood where none can come and planned longer
  planners::Foothold foothold;
  double planning_ms = 0;
  double first_solution_ms = -1;     // when the planner had a plan to the goal (-1: none)
  long expansions = 0;
  planners::PlanStatus status = planners::PlanStatus::Invalid;
  std::string reason;                // the planner's, for anything but a plan to the goal
  int plan_steps = 0;                // the plan's length when this step was taken
  bool reused = false, after_change = false;
  int reused_prefix = 0;
  bool steps_over = false;           // the swing crossed an obstacle between the feet
  bool cuts_corner = false;          // the swing passed over the corner of an obstacle
  std::string collision;             // why the step was unsafe in the true world, or empty
  bool near_miss = false;            // a mover came within the checks' 4 cm of a foot, not onto it
};

struct WalkRun {
  int index = 0;
  maps::Pose2 start;
  std::vector<maps::Obstacle> obstacles;  // as they were at the start of the run
  std::vector<WalkStep> steps;
  std::vector<planners::PlannedStep> last_plan;
  std::vector<Eigen::Vector2d> goals_visited;
  double end_time = 0;
  int goals_reached = 0, goal_moves = 0, pushes = 0, collisions = 0, near_misses = 0;
  // A single goal: reached without collision (and on the top tread, if asked). A
  // moving goal (a tour): walked the whole duration without collision.
  bool success = false;
  std::string outcome;  // "reached", "collision: why", "time out", "walked 600 s", ...
  // With perception: what it saw against the truth, and per step cycle how far the
  // stance foot the planner started from was from the real one (metres).
  std::optional<PerceptionAccuracy> perception;
  std::vector<double> stance_errors;
};

// Makes a run's perception, given the run's obstacles and the world at its start.
using PerceptionFactory = std::function<std::unique_ptr<WalkPerception>(const std::vector<maps::Obstacle>&, const WorldView&)>;

// Terrain for a scenario: a flat floor, or the height map of its terrain scene
// (which needs a GPU context; see maps::renderHeightMap).
maps::GridMap flatTerrain(const WalkScenario& scenario);
// The scenario's terrain: flat, or its scene's height map rendered top-down on
// `context` (InputError without one).
maps::GridMap scenarioTerrain(const WalkScenario& scenario, gpu::Context* context);

// One run: `index` picks the start (with several starts) and seeds the randomisation.
// With `perception`, the planner plans in what it perceives and starts each plan
// from the feet where the steps taken put them, moved to where the perceived robot
// pose places them (the thesis's kinematics relative to the backpack markers) when
// the two differ by more than 1 cm or 1 degree; each step is taken relative to the
// real stance foot, as a walking robot takes it.
// `observer`, if given, sees every step cycle as it ends (bench soak samples memory there).
using StepObserver = std::function<void(const WalkStep&)>;
WalkRun simulateWalk(const WalkScenario& scenario, const maps::GridMap& terrain, int index, const PerceptionFactory& perception = {},
                     const StepObserver& observer = {});

}  // namespace sensable::bench

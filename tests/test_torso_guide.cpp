// The torso guide (planners/footstep/torso_guide.h): with a visibility term the
// search must circle a target facing it, and without heading in its estimate it
// finds no way within the same expansion budget.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/maps/timed_map.h"
#include "planners/footstep/footstep_planner.h"
#include "planners/footstep/visibility_cost.h"
#include "robots/robot_model.h"

using namespace sensable;
using namespace sensable::planners;

namespace {

// The keep-in-view course on a flat floor: the target box in the middle, the start in
// front of it and the goal behind it.
struct Course {
  robots::RobotModel robot = robots::loadRobot(robots::robotFile("hrp2"));
  maps::TimedMap map{[] {
                       maps::GridMap m = maps::GridMap::covering({-3, -2.8}, {4, 2.8}, 0.01);
                       m.add(maps::kHeight, 0.0f);
                       return m;
                     }(),
                     {maps::Obstacle::box("target", 0.45, 0.4, 0.45, {0.45, 0, 0})}};
  Eigen::Vector3d target{0.45, 0, 0.225};

  PlanningProblem problem() const {
    PlanningProblem p;
    p.map = &map;
    p.robot = &robot;
    p.start = Stance::standing({-2, 0, 0}, robot.stance_width);
    p.goal.position = {3, 0};
    p.goal.tolerance = 0.2;
    VisibilityCostOptions o;
    o.camera_height = *robot.camera_height;
    o.cost.limits = robot.head->limits;
    p.costs = {std::make_shared<VisibilityCost>(target, o)};
    return p;
  }
};

PlannerOptions withGuide(bool guide) {
  PlannerOptions o;
  o.anytime = false;
  o.weight = 6;
  o.termination = Termination::expansionCount(60'000);
  o.torso_guide.enabled = guide;
  return o;
}

}  // namespace

TEST_CASE("the torso guide leads a visibility-aware search round the target it keeps in view", "[planner][visibility]") {
  const Course course;
  const PlanningProblem problem = course.problem();
  const Plan guided = FootstepPlanner(withGuide(true)).plan(problem);
  REQUIRE(guided.status == PlanStatus::Reached);
  double visibility = 0;
  Foothold stance = problem.start.stanceFoot();
  const maps::MapAtTime at = course.map.at(0);
  for (const PlannedStep& s : guided.steps) visibility += problem.costs[0]->cost(stance, s.foothold, at), stance = s.foothold;
  INFO(guided.steps.size() << " steps, visibility " << visibility << ", " << guided.expansions << " expansions");
  CHECK(visibility / double(guided.steps.size()) < 0.5);  // the thesis's aware plan: 0.17 a step
  const Plan blind = FootstepPlanner(withGuide(false)).plan(problem);
  CHECK(blind.status != PlanStatus::Reached);  // the same budget, no heading in the estimate
}

TEST_CASE("the torso guide's moves follow the robot's actions", "[planner]") {
  const robots::RobotModel hrp2 = robots::loadRobot(robots::robotFile("hrp2"));
  const TorsoMotion m = FootstepPlanner().torsoMotion(hrp2);
  // Walking on with 30 cm actions, each foot swings 60 cm past the other: the torso
  // goes 30 cm a step.
  CHECK(m.advanceAt(0) == Approx(0.3));
  CHECK(m.advanceAt(0) > m.advanceAt(M_PI / 2));  // side-steps are short
  CHECK(m.advanceAt(M_PI / 2) == Approx(m.advanceAt(-M_PI / 2)));  // either foot may lead
  CHECK(m.max_turn > 0);
  CHECK(m.max_turn < M_PI / 4);
}

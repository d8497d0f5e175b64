// The view task of perception-aware footstep planning (planners/perception/view_task.h):
// its terms from the robot's head, its per-step measures, and its refusals.
#include <cmath>

#include "engine/core/error.h"
#include "engine/render/scene.h"
#include "planners/footstep/footstep_planner.h"
#include "planners/perception/view_task.h"
#include "robots/robot_model.h"
#include "support/gpu_test.h"

using namespace sensable;
using namespace sensable::planners;

namespace {

// A 4 m square of floor round a 40 cm target box standing `target_height` up, and a
// 1.5 m wall beside it (boxes stand on their base).
render::Scene course(double target_height) {
  return render::parseScene(R"({"objects": [
    {"name": "box", "shape": {"type": "box", "size": [0.4, 0.4, 0.4]}, "pose": {"translation": [0, 0, )" +
                                std::to_string(target_height) + R"(]}},
    {"name": "wall", "shape": {"type": "box", "size": [0.1, 1.0, 1.5]}, "pose": {"translation": [-0.6, 0, 0]}}]})",
                            "course.json", ".");
}

Goal corner() {
  Goal g;
  g.position = {1.5, 1.5};
  g.tolerance = 0.2;
  return g;
}

maps::TimedMap flat() {
  maps::GridMap m = maps::GridMap::covering({-2, -2}, {2, 2}, 0.02);
  m.add(maps::kHeight, 0.0f);
  m.add(maps::kOccupancy, 0.0f);
  return maps::TimedMap(std::move(m), {});
}

}  // namespace

GPU_TEST_CASE("view task: terms from the robot's head, measures per step, hidden behind a wall", "[planner][visibility][gpu]") {
  const render::Scene scene = course(0.2);
  const robots::RobotModel hrp2 = robots::loadRobot(robots::robotFile("hrp2"));
  ViewTask task;
  task.target = "box";
  const ViewCosts view(test::context(), scene, task, hrp2, "course.yaml");
  CHECK(view.aim().z() == Approx(0.4));  // the box's centre
  const CostTerms terms = view.terms({ViewTerm::Visibility, ViewTerm::Occlusion});
  REQUIRE(terms.size() == 2);
  CHECK(terms[0]->name() == "visibility");
  CHECK(terms[1]->name() == "occlusion");
  // Standing 1.6 m in front of the box facing it, then (the feet far apart between)
  // 1.6 m behind the wall, facing the box: the wall hides it.
  const maps::TimedMap map = flat();
  const Stance start = Stance::standing({1.6, 0, M_PI}, hrp2.stance_width);
  std::vector<PlannedStep> steps(3);
  steps[0].foothold = start.swingFoot();
  steps[1].foothold = {Foot::Right, {-1.6, 0.6, 0}, 0};
  steps[2].foothold = {Foot::Left, {-1.6, -0.6, 0}, 0};
  const std::vector<StepView> seen = view.along(start, steps, map);
  REQUIRE(seen.size() == 3);
  CHECK(seen[0].visibility == 0);
  CHECK(seen[0].occlusion < 0.5);
  CHECK(seen[0].covariance < 10);
  CHECK(seen[2].visibility == 0);  // 32 degrees down, straight ahead
  CHECK(seen[2].occlusion > 9);
  CHECK(seen[2].covariance == 10);  // nothing of it in view: the translation is unconstrained
  CHECK(view.unseenFromEverywhere(map, corner(), true) == std::nullopt);
}

GPU_TEST_CASE("view task: a target out of reach of every view, not in the scene, or a robot without a head is refused", "[planner][visibility][gpu]") {
  const robots::RobotModel hrp2 = robots::loadRobot(robots::robotFile("hrp2"));
  const maps::TimedMap map = flat();
  ViewTask task;
  task.target = "box";
  // 10 m up: more than 65 degrees above the camera (45 of pitch and half the view)
  // from anywhere on the 4 m square.
  const render::Scene high = course(10.0);
  const ViewCosts up(test::context(), high, task, hrp2, "high.yaml");
  const auto why = up.unseenFromEverywhere(map, corner(), true);
  REQUIRE(why);
  CHECK_THAT(*why, Catch::Contains("the target 'box' is out of view from all") && Catch::Contains("places the robot can walk to"));

  const render::Scene scene = course(0.2);
  task.target = "cup";
  CHECK_THROWS_WITH(ViewCosts(test::context(), scene, task, hrp2, "course.yaml"),
                    Catch::Contains("course.yaml: view.target: 'cup' is not an object of course.json"));
  task.target = "box";
  robots::RobotModel headless = hrp2;
  headless.camera_height.reset();
  CHECK_THROWS_WITH(ViewCosts(test::context(), scene, task, headless, "course.yaml"),
                    Catch::Contains("hrp2.yaml: camera_height: is missing; perception-aware planning needs it"));
  headless = hrp2;
  headless.head.reset();
  CHECK_THROWS_WITH(ViewCosts(test::context(), scene, task, headless, "course.yaml"), Catch::Contains("hrp2.yaml: head: is missing"));
}

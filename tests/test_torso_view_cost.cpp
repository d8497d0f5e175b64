// The footstep planner's torso view terms on the shaded square: occlusion (thesis §8.5), the
// GPU engine's hidden fraction ten times over, asked once per expansion, and the predicted
// translation deviation (beyond the thesis).
#include <cmath>

#include "engine/maps/timed_map.h"
#include "planners/footstep/footstep_planner.h"
#include "robots/robot_model.h"
#include "engine/visibility/visibility_engine.h"
#include "engine/visibility/predicted_covariance.h"
#include "planners/perception/torso_view_cost.h"
#include "support/gpu_test.h"
#include "engine/render/scene.h"
#include "support/square_scene.h"

using namespace sensable;
using namespace sensable::planners;

namespace {

maps::TimedMap flatMap() {  // 10 m square about the origin
  maps::GridMap floor(0.1, {-5, -5}, 100, 100);
  floor.add(maps::kHeight, 0);
  return maps::TimedMap(std::move(floor), {});
}

StepPair stepsAt(double x, double y) {
  return {Foothold{Foot::Left, {x, y + 0.1, 0}, 0}, Foothold{Foot::Right, {x, y - 0.1, 0}, 0}};
}

}  // namespace

GPU_TEST_CASE("occlusion cost: 0 in the open, most of 10 under the shade, one batch per expansion", "[planner][visibility][gpu]") {
  const render::Scene scene = test::squareScene();  // a 1 m square on the floor, a shade 1 m over its x > 0 half
  visibility::VisibilityEngine engine(test::context(), scene);
  const visibility::VisibilityQuery query = test::downQuery(0);
  TorsoViewOptions exact;  // 5 cm cells, no cells fetched beyond those asked for
  exact.cache_cell = 0.05;
  exact.prefetch_radius = 0;
  OcclusionCost term(engine, query, Eigen::Vector3d::Zero(), exact);
  const maps::TimedMap flat = flatMap();
  const maps::MapAtTime map = flat.at(0);

  // With the default prefetch, the cells round a new one come in the same batch.
  OcclusionCost ahead(engine, query, Eigen::Vector3d::Zero());
  ahead.prepare(std::vector<StepPair>{stepsAt(-3, 0)});
  CHECK(ahead.batches() == 1);
  CHECK(ahead.evaluated() == 49);  // 7 x 7 cells of 10 cm: 30 cm round it
  ahead.prepare(std::vector<StepPair>{stepsAt(-2.8, 0.2)});
  CHECK(ahead.batches() == 1);  // already there

  // An expansion's steps, prepared together: one submission for all their cells.
  const std::vector<StepPair> steps{stepsAt(-3, 0), stepsAt(-2.5, 0.5), stepsAt(0.25, 0), stepsAt(0.25, 0.02)};
  term.prepare(steps);
  CHECK(term.batches() == 1);
  CHECK(term.evaluated() == 3);  // the last two share a 5 cm cell
  const double open = term.cost(steps[0].stance, steps[0].step, map);
  const double shaded = term.cost(steps[2].stance, steps[2].step, map);
  CHECK(term.batches() == 1);  // answered from the cache
  CHECK(open < 0.2);   // 3 m off to the side, above the shade: it hides almost none of the square
  CHECK(shaded > 4);   // over the shade at 1.4 m: it hides about half
  CHECK(shaded <= 10);
  CHECK(term.cost(steps[3].stance, steps[3].step, map) == shaded);

  // A cell not prepared is asked for alone; a moved target empties the cache.
  term.torsoCost({-1, -1}, 0);
  CHECK(term.batches() == 2);
  term.setTarget(Eigen::Vector3d(0, 0, 0.01));
  CHECK(term.evaluated() == 0);
  CHECK_THROWS_WITH(term.setTarget(Eigen::Vector3d(NAN, 0, 0)), Catch::Contains("target: is not finite"));
}

GPU_TEST_CASE("a footstep plan asks the occlusion term once per expansion, for all its steps", "[planner][visibility][gpu]") {
  const render::Scene scene = test::squareScene();
  visibility::VisibilityEngine engine(test::context(), scene);
  const auto term = std::make_shared<OcclusionCost>(engine, test::downQuery(0), Eigen::Vector3d::Zero());
  const maps::TimedMap flat = flatMap();
  const robots::RobotModel robot = robots::loadRobot(std::string(SENSABLE_SOURCE_DIR) + "/robots/hrp2.yaml");
  PlanningProblem problem;
  problem.map = &flat;
  problem.robot = &robot;
  problem.start = Stance::standing({-1.5, -1.2, 0}, robot.stance_width);
  problem.goal.position = {0.5, -1.2};
  problem.costs = {term};
  PlannerOptions options;
  options.anytime = false;
  options.termination = Termination::expansionCount(200'000);
  const Plan plan = FootstepPlanner(options).plan(problem);
  REQUIRE(plan.status == PlanStatus::Reached);
  INFO(plan.expansions << " expansions, " << term->batches() << " batches, " << term->evaluated() << " torso cells");
  CHECK(term->batches() <= std::size_t(plan.expansions));
  // Each expansion's new torso cells come in one batch: fewer batches than cells
  // (measured: 345 cells in 150 batches over 1486 expansions; most find theirs cached).
  CHECK(term->batches() < term->evaluated());
}

GPU_TEST_CASE("the occlusion term's heuristic costmap: sampled in batches, kept until the target moves", "[planner][visibility][gpu]") {
  const render::Scene scene = test::squareScene();
  visibility::VisibilityEngine engine(test::context(), scene);
  OcclusionCost term(engine, test::downQuery(0), Eigen::Vector3d::Zero());
  const maps::TimedMap flat = flatMap();
  const maps::GridGeometry grid{0.5, {-5, -5}, 20, 20};
  const auto bounds = term.torsoCostBounds(grid, flat.terrain());
  REQUIRE(bounds);
  const std::size_t batches = term.batches();
  CHECK(batches >= 1);
  // A bound never exceeds the cost of a torso in its cell.
  for (const Eigen::Vector2d& torso : {Eigen::Vector2d(0.25, 0), Eigen::Vector2d(-3, 0), Eigen::Vector2d(2.2, -1.3)}) {
    const maps::Cell c = grid.cellOf(torso);
    CHECK((*bounds)(c.row, c.col) <= term.torsoCost(torso, 0) + 1e-6);
  }
  CHECK((*bounds)(grid.cellOf({-3, 0}).row, grid.cellOf({-3, 0}).col) < 0.2);
  term.torsoCostBounds(grid, flat.terrain());
  CHECK(term.batches() == batches + 3);  // the three torsoCost calls; the samples were kept
  term.setTarget(Eigen::Vector3d(0, 0, 0.01));
  term.torsoCostBounds(grid, flat.terrain());
  CHECK(term.batches() > batches + 3);
}

TEST_CASE("the covariance term charges the predicted translation deviation, full cost where nothing is seen", "[planner][visibility]") {
  const render::Scene scene = test::squareScene();
  const visibility::CovariancePredictor predictor(scene);
  CovarianceCost term(predictor, test::downQuery(0), Eigen::Vector3d::Zero(), 0.1);  // 10 at 10 cm
  const double open = term.torsoCost({-1.5, 0}, 0);    // beside the shade: the square's four edges in view
  const double shaded = term.torsoCost({0.3, 0}, 0);   // over the shade: half the square's outline hidden
  INFO("open " << open << ", shaded " << shaded);
  CHECK(open > 0.5);  // measured 3.0: a 3 cm deviation, pixels of 1.5 cm seen obliquely
  CHECK(open < 6);
  CHECK(shaded == 10);  // what is left in view leaves the translation unconstrained
  CHECK(term.torsoCost({0.3, 0}, 5) <= 10);
  CHECK_THROWS_WITH(CovarianceCost(predictor, test::downQuery(0), Eigen::Vector3d::Zero(), 0), Catch::Contains("sd_limit: must be a positive"));
}

GPU_TEST_CASE("the occlusion costmap behind an occluder ignores samples on top of it", "[planner][visibility][gpu]") {
  // The occlusion course: brick stairs stood on end, 1.2 m tall, in front of the white ones.
  const render::Scene scene = render::loadScene(std::string(SENSABLE_SCENES_DIR) + "/occlusion_course.json");
  visibility::VisibilityEngine engine(test::context(), scene);
  visibility::VisibilityQuery query = test::downQuery(scene.findObject("stairs"));
  query.camera.fx = query.camera.fy = 160, query.camera.cx = 79.5, query.camera.cy = 59.5;  // 53 degrees wide
  OcclusionCost term(engine, query, Eigen::Vector3d(0, 2.45, 0.225));
  // The terrain the robot would map: the occluder's footprint 1.2 m up.
  maps::GridMap terrain = maps::GridMap::covering({-3.2, -1.4}, {3.2, 3.4}, 0.05);
  maps::GridMap::Layer& height = terrain.add(maps::kHeight, 0.0f);
  for (int r = 0; r < terrain.geometry().rows; ++r)
    for (int c = 0; c < terrain.geometry().cols; ++c) {
      const Eigen::Vector2d at = terrain.geometry().centre({r, c});
      if (std::abs(at.x()) < 0.45 && at.y() > 0.35 && at.y() < 0.8) height(r, c) = 1.2f;
    }
  const auto bounds = term.torsoCostBounds(terrain.geometry(), terrain);
  REQUIRE(bounds);
  // Right behind the occluder the target is hidden; a sample on its top sees over it
  // and must not lower the floor's bound there.
  const maps::Cell shadow = terrain.geometry().cellOf({0, 0.32});  // bracketed by samples at y = 0.2 and, on top, 0.4
  CHECK((*bounds)(shadow.row, shadow.col) > 5);
  const maps::Cell open = terrain.geometry().cellOf({-2.5, -0.2});
  CHECK((*bounds)(open.row, open.col) < 1);
}

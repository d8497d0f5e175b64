#include "bench/footstep_bench.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <numbers>

#include "bench/bench_util.h"
#include "bench/walk_scenario.h"
#include "bench/walk_sim.h"
#include "engine/gpu/context.h"
#include "engine/maps/scene_height_map.h"
#include "engine/maps/timed_map.h"
#include "engine/render/scene.h"
#include "planners/footstep/footstep_planner.h"

namespace sensable::bench {
namespace {

using nlohmann::json;

struct Case {
  std::string name;
  robots::RobotModel robot;
  std::unique_ptr<maps::TimedMap> map;
  planners::Stance start;
  planners::Goal goal;
};

// The ASIMO room's markers, with a few boxes too tall to step over, corner to corner.
Case roomCase() {
  const WalkScenario room = loadWalkScenario(std::string(SENSABLE_SCENES_DIR) + "/walk/asimo_room.yaml");
  Case c;
  c.name = "obstacle room (ASIMO)";
  c.robot = room.robot;
  std::vector<maps::Obstacle> obstacles = room.obstacles;
  obstacles.push_back(maps::Obstacle::box("crate", 0.25, 0.2, 0.4, {2.0, 2.4, 0.3}));
  obstacles.push_back(maps::Obstacle::box("bin", 0.15, 0.15, 0.5, {3.4, 1.8, 0}));
  obstacles.push_back(maps::Obstacle::box("cabinet", 0.4, 0.2, 0.9, {1.2, 3.0, 0}));
  c.map = std::make_unique<maps::TimedMap>(flatTerrain(room), obstacles);
  c.start = planners::Stance::standing({0.5, 0.5, 0.4}, c.robot.stance_width);
  c.goal.position = {4.5, 3.5};
  c.goal.tolerance = 0.15;
  return c;
}

// HRP-2 from 2.5 m away and 1.2 m aside, up onto the top tread of the white stairs.
Case stairsCase(const std::string& device) {
  const WalkScenario stairs = loadWalkScenario(std::string(SENSABLE_SCENES_DIR) + "/walk/hrp2_stairs.yaml");
  gpu::ContextOptions options;
  options.device = device;
  gpu::Context context(options);
  maps::SceneHeightOptions h;
  h.min = stairs.map_min, h.max = stairs.map_max, h.cell = stairs.resolution;
  h.ignore = {stairs.terrain.ignore.begin(), stairs.terrain.ignore.end()};
  Case c;
  c.name = "stair approach (HRP-2)";
  c.robot = stairs.robot;
  c.map = std::make_unique<maps::TimedMap>(maps::renderHeightMap(context, render::loadScene(stairs.terrain.scene), h),
                                           std::vector<maps::Obstacle>{});
  c.start = planners::Stance::standing({-2.5, 1.2, -0.3}, c.robot.stance_width);
  c.goal.position = stairs.goals.front();
  c.goal.tolerance = stairs.goal_tolerance;
  c.goal.both_feet = stairs.goal_both_feet;
  return c;
}

json benchCase(const Case& c, const FootstepBenchOptions& o) {
  planners::PlanningProblem problem;
  problem.map = c.map.get(), problem.robot = &c.robot, problem.start = c.start, problem.goal = c.goal;
  planners::PlannerOptions optimal_options;
  optimal_options.anytime = false;
  optimal_options.weight = 1;
  optimal_options.heuristic.kind = planners::HeuristicKind::Euclidean;
  optimal_options.time_budget = o.optimal_budget;
  optimal_options.lattice = o.lattice, optimal_options.yaw_bins = o.yaw_bins;
  const planners::Plan optimal = planners::FootstepPlanner(optimal_options).plan(problem);

  planners::PlannerOptions ours;
  ours.time_budget = o.budget;
  ours.lattice = o.lattice, ours.yaw_bins = o.yaw_bins;
  if (o.euclidean) ours.heuristic.kind = planners::HeuristicKind::Euclidean;
  if (o.weight > 0) ours.anytime = false, ours.weight = o.weight;
  if (o.anytime_weight > 0) ours.anytime_weight = o.anytime_weight;
  if (o.anytime_step > 0) ours.anytime_step = o.anytime_step;
  const planners::FootstepPlanner planner(ours);
  std::vector<double> first, total, rate, cost, steps, weights;
  int reached = 0;
  for (int i = 0; i < o.runs; ++i) {
    const planners::Plan p = planner.plan(problem);
    if (p.status != planners::PlanStatus::Reached) continue;
    ++reached;
    first.push_back(p.first_solution_ms);
    total.push_back(p.planning_ms);
    rate.push_back(p.expansions / (p.planning_ms / 1000));
    cost.push_back(p.cost);
    steps.push_back(double(p.steps.size()));
    weights.push_back(p.weight);
  }
  const bool have_optimal = optimal.status == planners::PlanStatus::Reached;
  const double ratio = have_optimal && !cost.empty() ? median(cost) / optimal.cost : 0;
  std::printf("%-24s %5.0f %9.1f %9.1f %10.0f %8.2f %8.2f %7.3f %9.0f %8s\n", c.name.c_str(), median(steps), median(first),
              median(total), median(rate), median(cost), have_optimal ? optimal.cost : 0.0, ratio, optimal.planning_ms,
              have_optimal ? "" : planners::name(optimal.status));
  return {{"case", c.name},
          {"runs", o.runs},
          {"reached", reached},
          {"steps_median", median(steps)},
          {"first_plan_ms_median", median(first)},
          {"planning_ms_median", median(total)},
          {"expansions_per_s_median", median(rate)},
          {"cost_median", median(cost)},
          {"final_weight_median", median(weights)},
          {"optimal", {{"status", planners::name(optimal.status)}, {"cost", optimal.cost}, {"steps", optimal.steps.size()},
                       {"planning_ms", optimal.planning_ms}, {"expansions", optimal.expansions}}},
          {"cost_ratio_to_optimal", ratio}};
}

}  // namespace

int runFootstepBench(const FootstepBenchOptions& o) {
  std::printf("footstep planning: anytime (ARA*, weight 2.5 down to 1) with a %.0f ms budget, %d runs per case; optimal: plain A*,"
              " admissible heuristic\n\n", o.budget * 1000, o.runs);
  std::printf("%-24s %5s %9s %9s %10s %8s %8s %7s %9s\n", "case", "steps", "first ms", "total ms", "exp/s", "cost", "optimal",
              "ratio", "A* ms");
  json report;
  report["budget_s"] = o.budget;
  report["cases"].push_back(benchCase(roomCase(), o));
  report["cases"].push_back(benchCase(stairsCase(o.device), o));
  std::printf("\nfirst ms: time to the first plan to the goal; total: the budget the anytime search then spends improving it.\n"
              "The thesis's planner (Chestnutt's, on ASIMO): 20-30 steps in about 1 s.\n");
  writeJson(report, o.json_path);
  return 0;
}

}  // namespace sensable::bench

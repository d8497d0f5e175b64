#include "bench/footstep_bench.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <memory>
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
  std::shared_ptr<const maps::TimedMap> map;
  std::vector<maps::Pose2> starts;  // one plan problem each; a case reports medians over them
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
  c.map = std::make_shared<maps::TimedMap>(flatTerrain(room), obstacles);
  c.starts = {{0.5, 0.5, 0.4}};
  c.goal.position = {4.5, 3.5};
  c.goal.tolerance = 0.15;
  return c;
}

// HRP-2 up onto the top tread of the white stairs: from the 15 starts of the stair
// scenario (thesis §6.11), and from 2.5 m away and 1.2 m aside, the hardest approach
// we know (it must side-step into line with the treads).
std::vector<Case> stairsCases(const std::string& device) {
  const WalkScenario stairs = loadWalkScenario(std::string(SENSABLE_SCENES_DIR) + "/walk/hrp2_stairs.yaml");
  gpu::ContextOptions options;
  options.device = device;
  gpu::Context context(options);
  Case c;
  c.robot = stairs.robot;
  c.map = std::make_shared<maps::TimedMap>(scenarioTerrain(stairs, &context), std::vector<maps::Obstacle>{});
  c.goal.position = stairs.goals.front();
  c.goal.tolerance = stairs.goal_tolerance;
  c.goal.both_feet = stairs.goal_both_feet;
  Case aside = c;
  c.name = "stair approach, 15 starts";
  c.starts = stairs.starts;
  aside.name = "stair approach, 1.2 m aside";
  aside.starts = {{-2.5, 1.2, -0.3}};
  return {c, aside};
}

struct StartResult {
  double first_ms = 0, total_ms = 0, rate = 0, cost = 0, steps = 0, optimal = 0, optimal_ms = 0;
  int reached = 0;
  bool have_optimal = false;
  double median_ratio = -1;  // a case's summary: the median of its starts' ratios
  double ratio() const { return median_ratio >= 0 ? median_ratio : have_optimal && reached > 0 ? cost / optimal : 0; }
};

StartResult benchStart(const Case& c, const maps::Pose2& start, const FootstepBenchOptions& o) {
  planners::PlanningProblem problem;
  problem.map = c.map.get(), problem.robot = &c.robot, problem.goal = c.goal;
  problem.start = planners::Stance::standing(start, c.robot.stance_width);
  planners::PlannerOptions optimal_options;
  optimal_options.anytime = false;
  optimal_options.weight = 1;
  optimal_options.heuristic.kind = planners::HeuristicKind::Euclidean;
  optimal_options.termination.seconds = o.optimal_budget;
  optimal_options.lattice = o.lattice, optimal_options.yaw_bins = o.yaw_bins;
  const planners::Plan optimal = planners::FootstepPlanner(optimal_options).plan(problem);

  planners::PlannerOptions ours;
  ours.termination.seconds = o.budget;
  ours.lattice = o.lattice, ours.yaw_bins = o.yaw_bins;
  if (o.euclidean) ours.heuristic.kind = planners::HeuristicKind::Euclidean;
  if (o.weight > 0) ours.anytime = false, ours.weight = o.weight;
  if (o.anytime_weight > 0) ours.anytime_weight = o.anytime_weight;
  if (o.anytime_step > 0) ours.anytime_step = o.anytime_step;
  const planners::FootstepPlanner planner(ours);
  std::vector<double> first, total, rate, cost, steps;
  StartResult r;
  for (int i = 0; i < o.runs; ++i) {
    const planners::Plan p = planner.plan(problem);
    if (p.status != planners::PlanStatus::Reached) continue;
    ++r.reached;
    first.push_back(p.first_solution_ms);
    total.push_back(p.planning_ms);
    rate.push_back(p.expansions / (p.planning_ms / 1000));
    cost.push_back(p.cost);
    steps.push_back(double(p.steps.size()));
  }
  r.first_ms = median(first), r.total_ms = median(total), r.rate = median(rate), r.cost = median(cost), r.steps = median(steps);
  r.have_optimal = optimal.status == planners::PlanStatus::Reached;
  r.optimal = optimal.cost, r.optimal_ms = optimal.planning_ms;
  return r;
}

void printRow(const std::string& name, const StartResult& r) {
  std::printf("%-28s %5.0f %9.1f %9.1f %10.0f %8.2f %8.2f %7.3f %9.0f %s\n", name.c_str(), r.steps, r.first_ms, r.total_ms, r.rate,
              r.cost, r.have_optimal ? r.optimal : 0.0, r.ratio(), r.optimal_ms,
              r.reached == 0 ? "no plan in the budget" : r.have_optimal ? "" : "no optimal plan in its budget");
}

json benchCase(const Case& c, const FootstepBenchOptions& o) {
  std::vector<StartResult> results;
  json starts = json::array();
  for (std::size_t i = 0; i < c.starts.size(); ++i) {
    const StartResult r = benchStart(c, c.starts[i], o);
    results.push_back(r);
    const maps::Pose2& s = c.starts[i];
    if (c.starts.size() > 1) printRow("  start " + std::to_string(i), r);
    starts.push_back({{"start", {s.x, s.y, s.yaw}}, {"runs", o.runs}, {"reached", r.reached}, {"steps_median", r.steps},
                      {"first_plan_ms_median", r.first_ms}, {"planning_ms_median", r.total_ms},
                      {"expansions_per_s_median", r.rate}, {"cost_median", r.cost},
                      {"optimal", {{"reached", r.have_optimal}, {"cost", r.optimal}, {"planning_ms", r.optimal_ms}}},
                      {"cost_ratio_to_optimal", r.ratio()}});
  }
  // The case: medians over its starts; a start without a plan counts as the budget in
  // the time to a first plan and is left out of the rest.
  auto over = [&](auto field) {
    std::vector<double> v;
    for (const StartResult& r : results)
      if (r.reached) v.push_back(field(r));
    return median(v);
  };
  StartResult summary;
  summary.steps = over([](const StartResult& r) { return r.steps; });
  std::vector<double> first;
  for (const StartResult& r : results) first.push_back(r.reached ? r.first_ms : o.budget * 1000);
  summary.first_ms = median(first);
  summary.total_ms = over([](const StartResult& r) { return r.total_ms; });
  summary.rate = over([](const StartResult& r) { return r.rate; });
  summary.cost = over([](const StartResult& r) { return r.cost; });
  summary.optimal = over([](const StartResult& r) { return r.optimal; });
  summary.optimal_ms = over([](const StartResult& r) { return r.optimal_ms; });
  summary.reached = int(std::count_if(results.begin(), results.end(), [](const StartResult& r) { return r.reached > 0; }));
  std::vector<double> ratios;
  double worst = 0;
  for (const StartResult& r : results)
    if (r.reached && r.have_optimal) ratios.push_back(r.ratio()), worst = std::max(worst, r.ratio());
  const double ratio = median(ratios);
  summary.have_optimal = !ratios.empty();
  summary.median_ratio = ratio;
  printRow(c.name, summary);
  if (c.starts.size() > 1) std::printf("%-28s median cost ratio %.3f, worst %.3f, %d of %zu starts planned\n", "", ratio, worst,
                                       summary.reached, c.starts.size());
  return {{"case", c.name},
          {"starts", starts},
          {"first_plan_ms_median", summary.first_ms},
          {"planning_ms_median", summary.total_ms},
          {"expansions_per_s_median", summary.rate},
          {"cost_ratio_to_optimal_median", ratio},
          {"cost_ratio_to_optimal_worst", worst},
          {"starts_planned", summary.reached}};
}

}  // namespace

int runFootstepBench(const FootstepBenchOptions& o) {
  const planners::PlannerOptions defaults;
  const double first_weight = o.anytime_weight > 0 ? o.anytime_weight : defaults.anytime_weight;
  const double step = o.anytime_step > 0 ? o.anytime_step : defaults.anytime_step;
  char search[96];
  if (o.weight > 0)
    std::snprintf(search, sizeof search, "weighted A* (weight %.2f)", o.weight);
  else
    std::snprintf(search, sizeof search, "anytime (ARA*, weight %.2f down by %.2f to 1)", first_weight, step);
  std::printf("%s\nfootstep planning: %s, %s heuristic, %.0f ms budget, %d runs per start; optimal: plain A*, Euclidean bounds\n\n",
              machineLine().c_str(), search, o.euclidean ? "Euclidean" : "grid (Dijkstra)", o.budget * 1000, o.runs);
  std::printf("%-28s %5s %9s %9s %10s %8s %8s %7s %9s\n", "case", "steps", "first ms", "total ms", "exp/s", "cost", "optimal",
              "ratio", "A* ms");
  json report;
  report["machine"] = machineJson();
  report["budget_s"] = o.budget;
  report["cases"].push_back(benchCase(roomCase(), o));
  for (const Case& c : stairsCases(o.device)) report["cases"].push_back(benchCase(c, o));
  std::printf("\nfirst ms: time to the first plan to the goal; total: the budget the anytime search then spends improving it.\n"
              "A case of several starts reports medians over them (a start with no plan counts as the whole budget).\n"
              "The thesis's planner (Chestnutt's, on ASIMO): 20-30 steps in about 1 s.\n");
  writeJson(report, o.json_path);
  return 0;
}

}  // namespace sensable::bench

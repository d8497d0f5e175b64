#include "bench/perception_footsteps_bench.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>

#include "bench/bench_util.h"
#include "bench/head_camera_walk.h"
#include "bench/walk_scenario.h"
#include "bench/walk_sim.h"
#include "engine/core/error.h"
#include "engine/gpu/context.h"
#include "engine/render/scene.h"
#include "planners/footstep/footstep_planner.h"
#include "planners/perception/view_task.h"

namespace sensable::bench {
namespace {

using nlohmann::json;
using planners::ViewTerm;

// Thesis §8.4.1, §8.4.2 and §8.6: steps, cost per step (visibility; occlusion for the
// occlusion course) and seconds to plan, aware and unaware.
struct ThesisFigures {
  int aware_steps, unaware_steps;
  double aware_per_step, unaware_per_step, aware_s, unaware_s;
};
const std::map<std::string, ThesisFigures> kThesis = {
    {"keep-in-view", {50, 17, 0.17, 8.65, 7.0, -1}},
    {"stair-climb", {28, 20, 0.03, 6.01, 5.09, 6.22}},
    {"occlusion", {91, 47, 0.02, 4.10, 33.89, 18.90}},
};
// §8.8.1: the foot's localisation error at the top of the stairs, replanning and not.
constexpr double kThesisReplannedFootError = 0.03, kThesisOpenLoopFootError[2] = {0.05, 0.10};

struct Side {
  std::string name;
  std::vector<ViewTerm> terms;
  bool replan = false;  // the closed loop replans every step from the localised feet
};

// Thesis §8.7: at each landing the planner plans again from where the robot believes
// it stands, within the step's budget, keeping what is left of its last plan where
// it still holds, and the robot takes the first step of the best plan.
StepSource replanning(const WalkScenario& s, const planners::ViewCosts& view, const maps::TimedMap& map, const Side& side,
                      const planners::PlanningProblem& first, std::size_t max_steps, std::shared_ptr<std::string> stopped,
                      std::shared_ptr<int> kept) {
  auto planner = std::make_shared<planners::FootstepPlanner>([&] {
    planners::PlannerOptions o = s.planner;
    o.termination = s.budget.termination(s.budget.step);
    // The believed feet stand where the robot stands, even where the belief puts a
    // sole over a tread's edge.
    o.trust_start = true;
    return o;
  }());
  auto last = std::make_shared<planners::Plan>();
  return [=, &view, &map](std::size_t k, const planners::Stance& believed) -> std::optional<planners::PlannedStep> {
    if (k >= max_steps) {
      *stopped = "the step limit (" + std::to_string(max_steps) + ")";
      return std::nullopt;
    }
    planners::PlanningProblem problem = first;
    problem.map = &map;
    problem.start = believed;
    problem.costs = view.terms(side.terms);
    if (problem.goal.reachedBy(believed.stanceFoot(), believed.swingFoot()) && k > 0) return std::nullopt;
    // The last plan's steps after the one taken, as seeds; dropped if the belief moved.
    planners::Plan previous;
    if (last->steps.size() > 1) {
      previous = *last;
      previous.steps.erase(previous.steps.begin());
    }
    planners::Plan fresh = previous.steps.empty() ? planner->plan(problem) : planner->replan(problem, previous);
    if (!fresh.ok() || fresh.steps.empty()) {
      // No plan from the belief (a foot believed a centimetre over a riser finds every
      // step refused): the rest of the last plan goes on, as the robot would walk it.
      if (previous.steps.empty()) {
        *stopped = "step " + std::to_string(k) + ": " + planners::name(fresh.status) + (fresh.reason.empty() ? "" : ": " + fresh.reason);
        return std::nullopt;
      }
      ++*kept;
      const planners::Foothold planned_stance = last->steps.front().foothold;
      fresh = previous;
      fresh.steps.front().foothold.pose = believed.stanceFoot().pose.compose(planned_stance.pose.relative(previous.steps.front().foothold.pose));
    }
    *last = fresh;
    return last->steps.front();
  };
}

json sideJson(gpu::Context& context, const render::Scene& scene, const WalkScenario& s, const planners::ViewCosts& view,
             const maps::TimedMap& map, const Side& side, const PerceptionFootstepsOptions& options) {
  const int runs = options.runs;
  const planners::FootstepPlanner planner([&] {
    planners::PlannerOptions o = s.planner;
    o.termination = s.budget.termination(s.budget.first > 0 ? s.budget.first : s.budget.step);
    return o;
  }());
  planners::PlanningProblem problem;
  problem.map = &map;
  problem.robot = &s.robot;
  problem.start = planners::Stance::standing(s.starts.front(), s.robot.stance_width);
  problem.goal.position = s.goals.front();
  problem.goal.tolerance = s.goal_tolerance;
  problem.goal.both_feet = s.goal_both_feet;
  std::vector<double> first_ms, total_ms;
  planners::Plan plan;
  for (int run = 0; run < runs; ++run) {
    problem.costs = view.terms(side.terms);  // empty caches: every run pays for its own views
    plan = planner.plan(problem);
    first_ms.push_back(plan.first_solution_ms);
    total_ms.push_back(plan.planning_ms);
  }
  json out = {{"terms", json::array()}, {"status", planners::name(plan.status)}, {"steps", plan.steps.size()},
              {"plan_ms", median(first_ms)}, {"budget_ms", median(total_ms)}, {"expansions", plan.expansions}};
  for (ViewTerm t : side.terms) out["terms"].push_back(planners::name(t));
  if (plan.status != planners::PlanStatus::Reached) out["reason"] = plan.reason;
  double visibility = 0, occlusion = 0, covariance = 0;
  json per_step = json::array();
  for (const planners::StepView& v : view.along(problem.start, plan.steps, map)) {
    visibility += v.visibility, occlusion += v.occlusion, covariance += v.covariance;
    per_step.push_back({v.visibility, v.occlusion, v.covariance});
  }
  const double n = std::max<double>(1, double(plan.steps.size()));
  out["visibility_cost"] = visibility;
  out["occlusion_cost"] = occlusion;
  out["covariance_cost"] = covariance;
  out["cost_per_step"] = visibility / n;
  out["occlusion_per_step"] = occlusion / n;
  out["covariance_per_step"] = covariance / n;
  out["per_step"] = per_step;  // [visibility, occlusion, covariance] per step
  json footsteps = json::array();
  for (const planners::PlannedStep& step : plan.steps)
    footsteps.push_back({step.foothold.pose.x, step.foothold.pose.y, step.foothold.pose.yaw * 180 / EIGEN_PI, step.foothold.z});
  out["footsteps"] = footsteps;  // x, y, yaw (degrees), z of each landing
  out["closed_loop"] = nullptr;
  if (options.closed_loop && !plan.steps.empty()) {
    const auto started = std::chrono::steady_clock::now();
    auto stopped = std::make_shared<std::string>("the goal");
    auto kept = std::make_shared<int>(0);  // steps taken from the last plan when no new one came
    const HeadCameraWalk walk =
        side.replan
            ? walkWithHeadCamera(context, scene, view, problem.start, replanning(s, view, map, side, problem, 3 * plan.steps.size(), stopped, kept),
                                 options.walk)
                    : walkWithHeadCamera(context, scene, view, problem.start, plan.steps, options.walk);
    const Eigen::Vector2d midpoint = (walk.final_feet.first.pose.position() + walk.final_feet.second.pose.position()) / 2;
    json frames = json::array();
    for (const HeadCameraFrame& f : walk.frames)
      frames.push_back({{"t", f.time}, {"confidence", f.confidence}, {"nodes", f.nodes}, {"lost", f.lost}, {"aim_error_m", f.aim_error},
                        {"occlusion", f.occlusion}, {"head", {f.head_yaw, f.head_pitch}}, {"climbing", f.climbing},
                        {"true_foot", {f.true_foot.x, f.true_foot.y, f.true_foot.yaw}},
                        {"estimated_foot", {f.estimated_foot.x, f.estimated_foot.y, f.estimated_foot.yaw}}});
    out["closed_loop"] = {{"frames", walk.frames.size()}, {"tracker_lost_frames", walk.lost_frames},
                          {"tracker_lost_before_climb", walk.lost_before_climb}, {"estimated_delay_s", walk.estimated_delay},
                          {"final_foot_error_m", walk.final_foot_error}, {"mean_confidence", walk.mean_confidence},
                          {"replanned", side.replan}, {"steps_walked", walk.steps}, {"stopped_by", side.replan ? *stopped : "the plan's end"},
                          {"steps_kept_from_last_plan", *kept},
                          {"final_goal_distance_m", (midpoint - problem.goal.position).norm()},
                          {"final_feet_z", {walk.final_feet.first.z, walk.final_feet.second.z}},
                          {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()},
                          {"log", frames}};
  }
  return out;
}

}  // namespace

std::vector<std::string> thesisViewScenarios() {
  std::vector<std::string> out;
  for (const char* name : {"keep_in_view", "stair_climb", "occlusion_course", "stair_climb_replanning"})
    out.push_back(std::string(SENSABLE_SCENES_DIR) + "/walk/" + name + ".yaml");
  return out;
}

int runPerceptionFootstepsBench(const PerceptionFootstepsOptions& options) {
  gpu::ContextOptions context_options;
  context_options.device = options.device;
  gpu::Context context(context_options);
  if (options.runs < 1) throw InputError("bench perception-footsteps", "--runs", "must be at least 1");
  const auto& device = context.deviceInfo();
  std::printf("%s\nfirst plan to the goal: median of %d runs, each with empty cost caches; closed loop: frames lost by the tracker "
              "(before+while climbing / all), its mean confidence, the last foot's localisation error\n\n",
              machineLine(device.name, device.driver).c_str(), options.runs);
  json report = {{"machine", machineJson(device.name, device.driver)}, {"runs", options.runs}, {"scenarios", json::array()}};
  std::printf("%-14s %-9s %6s %9s %8s %9s %8s %8s %9s %11s %6s %6s   %s\n", "scenario", "side", "steps", "vis cost", "vis/step", "occl cost",
              "occl/st", "cov/st", "plan ms", "lost", "conf", "foot m", "thesis: steps, cost/step, s");
  for (const std::string& path : options.scenarios.empty() ? thesisViewScenarios() : options.scenarios) {
    const WalkScenario s = loadWalkScenario(path);
    if (!s.view) throw InputError(path, "view", "is missing: the bench compares perception-aware plans");
    const render::Scene scene = render::loadScene(s.terrain.scene);
    const planners::ViewCosts view(context, scene, s.view->task, s.robot, path);
    const maps::TimedMap map(scenarioTerrain(s, &context), s.obstacles);
    planners::Goal goal;
    goal.position = s.goals.front(), goal.tolerance = s.goal_tolerance;
    const bool occlusion = std::find(s.view->aware.begin(), s.view->aware.end(), ViewTerm::Occlusion) != s.view->aware.end();
    json entry = {{"name", s.name}, {"file", path}};
    if (const auto why = view.unseenFromEverywhere(map, goal, occlusion)) {
      entry["no_plan"] = *why;
      std::printf("%-14s no plan: %s\n", s.name.c_str(), why->c_str());
      report["scenarios"].push_back(entry);
      continue;
    }
    // A replanning course compares the aware plan walked with replanning against the
    // same plan walked as first made.
    const std::vector<Side> sides =
        s.view->replan ? std::vector<Side>{{"aware", s.view->aware, true}, {"unaware", s.view->aware, false}}
                       : std::vector<Side>{{"aware", s.view->aware}, {"unaware", s.view->unaware}, {"covariance", {ViewTerm::Visibility, ViewTerm::Covariance}}};
    for (const Side& side : sides) {
      const json r = sideJson(context, scene, s, view, map, side, options);
      entry[side.name] = r;
      std::string thesis;
      if (const auto t = kThesis.find(s.name); t != kThesis.end() && side.name != "covariance") {
        const bool aware = side.name == "aware";
        char text[96];
        std::snprintf(text, sizeof text, "%d, %.2f, %s", aware ? t->second.aware_steps : t->second.unaware_steps,
                      aware ? t->second.aware_per_step : t->second.unaware_per_step,
                      (aware ? t->second.aware_s : t->second.unaware_s) > 0
                          ? std::to_string(aware ? t->second.aware_s : t->second.unaware_s).substr(0, 5).c_str()
                          : "-");
        thesis = text;
      } else if (s.view->replan) {
        char text[96];
        if (side.replan)
          std::snprintf(text, sizeof text, "foot error about %.2f m", kThesisReplannedFootError);
        else
          std::snprintf(text, sizeof text, "foot error %.2f-%.2f m", kThesisOpenLoopFootError[0], kThesisOpenLoopFootError[1]);
        thesis = text;
      }
      const json& loop = r["closed_loop"];
      char lost[32] = "-", conf[16] = "-", foot[16] = "-";
      if (!loop.is_null()) {
        std::snprintf(lost, sizeof lost, "%d/%d", int(loop["tracker_lost_frames"]), int(loop["frames"]));
        if (int(loop["tracker_lost_before_climb"]) != int(loop["tracker_lost_frames"]))
          std::snprintf(lost, sizeof lost, "%d+%d/%d", int(loop["tracker_lost_before_climb"]),
                        int(loop["tracker_lost_frames"]) - int(loop["tracker_lost_before_climb"]), int(loop["frames"]));
        std::snprintf(conf, sizeof conf, "%.2f", double(loop["mean_confidence"]));
        std::snprintf(foot, sizeof foot, "%.3f", double(loop["final_foot_error_m"]));
      }
      std::printf("%-14s %-9s %6d %9.2f %8.3f %9.2f %8.3f %8.3f %9.1f %11s %6s %6s   %s%s\n", s.name.c_str(), side.name.c_str(), int(r["steps"]),
                  double(r["visibility_cost"]), double(r["cost_per_step"]), double(r["occlusion_cost"]), double(r["occlusion_per_step"]),
                  double(r["covariance_per_step"]), double(r["plan_ms"]), lost, conf, foot, thesis.c_str(),
                  r["status"] == "reached" ? "" : ("  [" + std::string(r["status"]) + "]").c_str());
    }
    report["scenarios"].push_back(entry);
  }
  writeJson(report, options.json_path);
  return 0;
}

}  // namespace sensable::bench

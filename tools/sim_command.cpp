#include "tools/cli_errors.h"
#include "tools/sim_command.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "bench/bench_util.h"
#include "bench/head_sensor_sim.h"
#include "bench/overhead_camera_sim.h"
#include "bench/walk_picture.h"
#include "bench/walk_sim.h"
#include "engine/gpu/context.h"

namespace sensable::tools {
namespace {

using nlohmann::json;

std::unique_ptr<gpu::Context> gpuContext(const std::string& device) {
  gpu::ContextOptions options;
  options.device = device;
  return std::make_unique<gpu::Context>(options);
}


// Planning time per cycle, and after a change (a push, a goal move) the time to the
// first plan that reaches the goal: the replanning latency (the anytime search goes
// on improving that plan for the rest of its budget).
struct PlanningStats {
  double median = 0, max = 0, after_change_median = 0, after_change_max = 0;
  int after_change_unsolved = 0;  // changes after which the budget ended without a plan to the goal
};

PlanningStats planningStats(const std::vector<bench::WalkStep>& steps) {
  std::vector<double> all, changed;
  PlanningStats p;
  for (const auto& s : steps) {
    all.push_back(s.planning_ms);
    if (!s.after_change) continue;
    if (s.first_solution_ms >= 0)
      changed.push_back(s.first_solution_ms);
    else
      ++p.after_change_unsolved;
  }
  p.median = bench::median(all);
  p.max = all.empty() ? 0 : *std::max_element(all.begin(), all.end());
  p.after_change_median = bench::median(changed);
  p.after_change_max = changed.empty() ? 0 : *std::max_element(changed.begin(), changed.end());
  return p;
}

json planningJson(const PlanningStats& p) {
  return {{"median_ms", p.median},
          {"max_ms", p.max},
          {"after_change_first_plan_median_ms", p.after_change_median},
          {"after_change_first_plan_max_ms", p.after_change_max},
          {"after_change_unsolved", p.after_change_unsolved}};
}

json stepJson(const bench::WalkStep& s) {
  json j = {{"time", s.time}, {"planning_ms", s.planning_ms}, {"first_solution_ms", s.first_solution_ms},
            {"expansions", s.expansions}, {"status", planners::name(s.status)},
            {"plan_steps", s.plan_steps}, {"reused", s.reused}, {"reused_prefix", s.reused_prefix}, {"after_change", s.after_change}};
  if (s.waited) {
    j["waited"] = true;
    if (s.thought) j["thought"] = true;
  } else {
    j["foot"] = robots::name(s.foothold.foot);
    j["foothold"] = {s.foothold.pose.x, s.foothold.pose.y, s.foothold.pose.yaw, s.foothold.z};
    j["steps_over"] = s.steps_over;
    j["cuts_corner"] = s.cuts_corner;
    if (s.escaped) j["escaped"] = true;
    if (s.near_miss) j["near_miss"] = true;
  }
  if (!s.collision.empty()) j["collision"] = s.collision;
  if (!s.reason.empty()) j["reason"] = s.reason;
  return j;
}

// The p-th percentile (nearest rank) and the largest, 0 for none.
std::pair<double, double> percentileAndMax(std::vector<double> v, double p) {
  if (v.empty()) return {0, 0};
  std::sort(v.begin(), v.end());
  return {v[std::min(v.size() - 1, std::size_t(std::ceil(p * double(v.size()))) - (p > 0 ? 1 : 0))], v.back()};
}

json errorsJson(const std::vector<double>& v, double scale) {
  const auto [p95, max] = percentileAndMax(v, 0.95);
  return {{"count", v.size()}, {"median", scale * bench::median(v)}, {"p95", scale * p95}, {"max", scale * max}};
}

json perceptionJson(const bench::PerceptionAccuracy& a, const std::vector<double>& stance_errors) {
  return {{"frames", a.frames},
          {"seconds_per_frame_median", bench::median(a.frame_seconds)},
          {"obstacle_error_cm", errorsJson(a.obstacle_errors, 100)},
          {"outline_shortfall_cm", errorsJson(a.outline_shortfalls, 100)},
          {"hidden_outline_shortfall_cm", errorsJson(a.hidden_outline_shortfalls, 100)},
          {"missed_obstacle_frames", a.missed_obstacles},
          {"hidden_missed_obstacle_frames", a.hidden_missed_obstacles},
          {"stray_track_frames", a.stray_tracks},
          {"merged_track_frames", a.merged_tracks},
          {"robot_error_cm", errorsJson(a.robot_errors, 100)},
          {"robot_yaw_error_deg", errorsJson(a.robot_yaw_errors, 180 / M_PI)},
          {"robot_unseen_frames", a.robot_unseen},
          {"goal_error_cm", errorsJson(a.goal_errors, 100)},
          {"stance_foot_error_cm", errorsJson(stance_errors, 100)},
          {"floor_cells_in_view", a.view_cells},
          {"obstacle_cells_in_view", a.obstacle_cells},
          {"obstacle_cells_missed", a.obstacle_cells_missed},
          {"false_obstacle_cells", a.false_obstacle_cells},
          {"height_error_cm", errorsJson(a.height_errors, 100)}};
}

// The summary line of what a perception mode saw, against the truth.
void printPerception(const std::string& type, const bench::PerceptionAccuracy& a, const std::vector<double>& stance_errors) {
  const double frame_ms = 1000 * bench::median(a.frame_seconds);
  if (type == "head-camera-homography") {
    std::printf("%s, %d frames, %.0f ms each: of the floor cells under obstacles in view, %.2f %% unmarked; %.3f %% of the cells in"
                " view marked away from every obstacle\n",
                type.c_str(), a.frames, frame_ms, 100.0 * double(a.obstacle_cells_missed) / double(std::max(1L, a.obstacle_cells)),
                100.0 * double(a.false_obstacle_cells) / double(std::max(1L, a.view_cells)));
    return;
  }
  if (type == "range-sensor") {
    const auto [p95, max] = percentileAndMax(a.height_errors, 0.95);
    std::printf("%s, %d frames, %.0f ms each: heights of the %zu cells seen within %.1f mm (median), %.1f mm (95 %%), %.1f mm (max),"
                " beside no step of the terrain\n",
                type.c_str(), a.frames, frame_ms, a.height_errors.size(), 1000 * bench::median(a.height_errors), 1000 * p95, 1000 * max);
    return;
  }
  const auto [obstacle_p95, obstacle_max] = percentileAndMax(a.obstacle_errors, 0.95);
  const double stance_max = percentileAndMax(stance_errors, 1.0).second;
  const auto [short_p99, short_max] = percentileAndMax(a.outline_shortfalls, 0.99);
  const auto [hidden_p99, hidden_max] = percentileAndMax(a.hidden_outline_shortfalls, 0.99);
  std::printf("%s, %d frames, %.0f ms each: obstacle centroids within %.1f cm (median), %.1f cm (95 %%), %.1f cm (max);"
              " true outlines out of the map's by %.1f cm (99 %%), %.1f cm (max), partly under the body %.1f cm (99 %%), %.1f cm (max);"
              " robot %.1f cm (median); stance foot %.1f cm (median), %.1f cm (max); %d stray and %d merged track-frames;"
              " obstacles missing from the map in %d frames in view, %d partly under the body\n",
              type.c_str(), a.frames, frame_ms, 100 * bench::median(a.obstacle_errors), 100 * obstacle_p95, 100 * obstacle_max,
              100 * short_p99, 100 * short_max, 100 * hidden_p99, 100 * hidden_max, 100 * bench::median(a.robot_errors), 100 * bench::median(stance_errors),
              100 * stance_max, a.stray_tracks, a.merged_tracks, a.missed_obstacles, a.hidden_missed_obstacles);
}

json runJson(const bench::WalkRun& r) {
  const PlanningStats p = planningStats(r.steps);
  int steps = 0, overs = 0, corners = 0, waits = 0;
  for (const auto& s : r.steps) {
    steps += !s.waited, waits += s.waited;
    overs += s.steps_over, corners += s.cuts_corner;
  }
  json j = {{"index", r.index},
            {"start", {r.start.x, r.start.y, r.start.yaw}},
            {"outcome", r.outcome},
            {"success", r.success},
            {"simulated_s", r.end_time},
            {"steps", steps},
            {"waits", waits},
            {"collisions", r.collisions},
            {"near_misses", r.near_misses},
            {"step_overs", overs},
            {"corner_cuts", corners},
            {"goals_reached", r.goals_reached},
            {"goal_moves", r.goal_moves},
            {"pushes", r.pushes},
            {"planning", planningJson(p)}};
  if (r.perception) j["perception"] = perceptionJson(*r.perception, r.stance_errors);
  j["log"] = json::array();
  for (const auto& s : r.steps) j["log"].push_back(stepJson(s));
  return j;
}

}  // namespace

void addSimWalkOptions(CLI::App& app, SimWalkOptions& o) {
  app.add_option("scenario", o.scenario, "the scenario file (YAML, see bench/walk_scenario.h)")->required()->check(existingFile());
  app.add_option("-o,--out", o.out_dir, "where walk.json and the pictures go (default: walk-<name>)");
  app.add_option("--runs", o.runs, "runs to make (default: the scenario's)")->check(atLeast(1));
  app.add_option("--first-run", o.first_run, "index of the first run: its obstacles, start and seeds (to repeat run N of a series)")
      ->check(atLeast(0))
      ->capture_default_str();
  app.add_option("--velocities", o.velocities, "whether the planner knows obstacle velocities (default: the scenario's)");
  app.add_option("--budget", o.budget, "planning budget per step, seconds (default: the scenario's)")->check(positive());
  app.add_option("--planning-clock", o.clock, "wall: plan against the clock; simulated: charge --expansion-rate expansions a second, "
                                              "the same on any machine (default: the scenario's)")
      ->check(oneOf({"wall", "simulated"}));
  app.add_option("--expansion-rate", o.expansion_rate, "expansions charged as a second of planning on the simulated clock")
      ->check(inRange(1, 1e9));
  app.add_option("--duration", o.duration, "simulated seconds per run at most (default: the scenario's)")->check(positive());
  app.add_option("--pictures", o.pictures, "PNG pictures for the first runs; failed runs always get one")->capture_default_str()->check(atLeast(0));
  app.add_option("--device", o.device, "Vulkan device for a terrain scene's height map and perception: index or name substring");
  app.add_option("--perception", o.perception, "what the planner sees through: none, overhead-camera, head-camera-homography or range-sensor (default: the scenario's)")->check(oneOf({"none", "overhead-camera", "head-camera-homography", "range-sensor"}));
}

int runSimWalk(const SimWalkOptions& o) {
  bench::WalkScenario s = bench::loadWalkScenario(o.scenario);
  if (o.runs > 0) s.runs = s.starts.size() > 1 ? std::min(o.runs, int(s.starts.size())) : o.runs;
  if (o.velocities) s.velocities_known = *o.velocities;
  if (o.budget > 0) s.budget.step = o.budget;
  if (!o.clock.empty()) s.budget.clock = *bench::PlanningBudget::clockNamed(o.clock);  // the option's check names only clocks
  if (o.expansion_rate > 0) s.budget.expansion_rate = o.expansion_rate;
  if (o.duration > 0) s.duration = o.duration;
  if (!o.perception.empty()) {
    s.perception.type = o.perception;
    bench::validatePerception(s.perception, "--perception");
  }
  std::unique_ptr<gpu::Context> context;
  if (!s.terrain.scene.empty() || s.perception.active()) context = gpuContext(o.device);
  const maps::GridMap terrain = bench::scenarioTerrain(s, context.get());
  bench::PerceptionFactory perception;
  if (s.perception.active())
    perception = [&](const std::vector<maps::Obstacle>& obstacles, const bench::WorldView& first) {
      return s.perception.onHead() ? bench::makeHeadSensorSim(*context, s, obstacles, terrain, first)
                                   : bench::makeOverheadCameraSim(*context, s, obstacles, first);
    };
  const std::filesystem::path out = o.out_dir.empty() ? "walk-" + s.name : o.out_dir;
  std::filesystem::create_directories(out);

  json report = {{"scenario", s.name}, {"file", s.path}, {"robot", s.robot.name}, {"velocities_known", s.velocities_known},
                 {"planning_budget_s", s.budget.step},
                 {"planning_clock", bench::PlanningBudget::name(s.budget.clock)},
                 {"expansion_rate", s.budget.expansion_rate}, {"perception", s.perception.type}, {"runs", json::array()}};
  std::printf("%-4s %-34s %6s %5s %5s %5s %5s %6s %10s %12s\n", "run", "outcome", "steps", "hits", "near", "overs", "cuts", "goals",
              "plan med", "replan max");
  int successes = 0;
  std::vector<bench::WalkStep> every_step;
  bench::PerceptionAccuracy all_seen;
  std::vector<double> stance_errors;
  for (int i = o.first_run; i < o.first_run + s.runs; ++i) {
    const bench::WalkRun run = bench::simulateWalk(s, terrain, i, perception);
    successes += run.success;
    json j = runJson(run);
    if (i - o.first_run < o.pictures || !run.success) {
      const std::string picture = (out / ("run-" + std::to_string(i) + ".png")).string();
      bench::writeWalkPicture(picture, s, terrain, run);
      j["picture"] = picture;
    }
    std::printf("%-4d %-34s %6d %5d %5d %5d %5d %6d %7.1f ms %9.1f ms\n", i, run.outcome.substr(0, 34).c_str(), int(j["steps"]),
                run.collisions, run.near_misses, int(j["step_overs"]), int(j["corner_cuts"]), run.goals_reached,
                double(j["planning"]["median_ms"]), double(j["planning"]["after_change_first_plan_max_ms"]));
    every_step.insert(every_step.end(), run.steps.begin(), run.steps.end());
    if (run.perception) {
      all_seen.merge(*run.perception);
      stance_errors.insert(stance_errors.end(), run.stance_errors.begin(), run.stance_errors.end());
    }
    report["runs"].push_back(std::move(j));
  }
  const PlanningStats p = planningStats(every_step);
  report["summary"] = {{"runs", s.runs},
                       {"successes", successes},
                       {"success_rate", double(successes) / s.runs},
                       {"planning", planningJson(p)}};
  std::printf("%d of %d runs succeeded (%.0f %%); planning median %.1f ms; after a change, a plan to the goal within %.1f ms"
              " (median %.1f ms; %d changes left without one when the budget ended)\n",
              successes, s.runs, 100.0 * successes / s.runs, p.median, p.after_change_max, p.after_change_median,
              p.after_change_unsolved);
  if (s.perception.active()) {
    report["summary"]["perception"] = perceptionJson(all_seen, stance_errors);
    printPerception(s.perception.type, all_seen, stance_errors);
  }
  bench::writeJson(report, (out / "walk.json").string());
  return successes == s.runs ? 0 : 1;
}

}  // namespace sensable::tools

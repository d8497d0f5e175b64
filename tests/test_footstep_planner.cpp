// The footstep planner: safety properties over random maps, optimality against
// exhaustive search, budgets, plan reuse, moving obstacles, joystick and bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "engine/core/error.h"
#include "engine/maps/cell_runs.h"
#include "planners/footstep/footstep_planner.h"
#include "planners/footstep/step_checker.h"
#include "planners/footstep/swing.h"

using namespace sensable;
using namespace sensable::maps;
using namespace sensable::planners;

namespace {

robots::RobotModel testRobot() {
  robots::RobotModel r;
  r.name = "test";
  r.foot_length = 0.2, r.foot_width = 0.1, r.stance_width = 0.2;
  r.leg_clearance = 0.1;
  r.step_duration = 0.7;
  r.actions = {{0, 0.2, 0}, {0.1, 0.2, 0}, {0.2, 0.2, 0}, {0.25, 0.2, 0}, {-0.1, 0.2, 0},
               {0, 0.28, 0}, {0.1, 0.2, 0.35}, {0.1, 0.2, -0.2}, {0.05, 0.22, 0.6}};
  return r;
}

GridMap floorMap(double width, double depth, double resolution = 0.01) {
  GridMap m = GridMap::covering({0, 0}, {width, depth}, resolution);
  m.add(kHeight, 0.0f);
  return m;
}

// Every occupied cell whose square overlaps the polygon with some area, by brute
// force over the map (a sole edge may lie exactly on a cell edge: that is no overlap).
int occupiedUnder(const GridMap& m, const Polygon& sole) {
  const Polygon p = grown(sole, -1e-6);
  const GridGeometry& g = m.geometry();
  int count = 0;
  const Eigen::AlignedBox2d box = bounds(p);
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      const Eigen::Vector2d lo = g.origin + g.resolution * Eigen::Vector2d(c, r);
      if (lo.x() > box.max().x() || lo.y() > box.max().y() || lo.x() + g.resolution < box.min().x() ||
          lo.y() + g.resolution < box.min().y())
        continue;
      const Polygon cell{lo, lo + Eigen::Vector2d(g.resolution, 0), lo + Eigen::Vector2d(g.resolution, g.resolution),
                         lo + Eigen::Vector2d(0, g.resolution)};
      if (m.layer(kOccupancy)(r, c) > 0.5f && intersects(p, cell)) ++count;
    }
  return count;
}

// The highest cell under the sole at a swing sample, if the sole is below it.
double swingIntrusion(const GridMap& m, const robots::RobotModel& robot, const PlannedStep& step, const Foothold& from) {
  double worst = 0;
  for (int i = 0; i <= 40; ++i) {
    const double s = i / 40.0;
    const Eigen::Vector3d p = swingPoint(step.swing_knots, s);
    const double yaw = from.pose.yaw + swingTurn(step.swing_knots, s) * wrapAngle(step.foothold.pose.yaw - from.pose.yaw);
    const Polygon sole = grown(transformed(robot.sole(), {p.x(), p.y(), yaw}), -1e-6);  // touching an edge is no overlap
    for (const CellRun& run : coveredCells(sole, m.geometry()).runs)
      for (int c = run.col_begin; c <= run.col_end; ++c)
        worst = std::max(worst, double(m.layer(kHeight)(run.row, c)) - p.z());
  }
  return worst;
}

PlanningProblem problemOn(const TimedMap& map, const robots::RobotModel& robot, const Pose2& start, const Eigen::Vector2d& goal) {
  PlanningProblem p;
  p.map = &map, p.robot = &robot;
  p.start = Stance::standing(start, robot.stance_width);
  p.goal.position = goal;
  p.goal.tolerance = 0.1;
  return p;
}

}  // namespace

TEST_CASE("footholds never touch obstacles and swing legs clear them on random maps", "[planner]") {
  std::mt19937 rng(5);
  const robots::RobotModel robot = testRobot();
  std::uniform_real_distribution<double> x(0.6, 2.4), y(0.3, 2.7), yaw(-1.5, 1.5), size(0.03, 0.25), top(0.0, 0.3);
  int plans = 0, steps = 0, step_overs = 0;
  for (int trial = 0; trial < 12; ++trial) {
    std::vector<Obstacle> obstacles;
    for (int i = 0; i < 8; ++i) obstacles.push_back(Obstacle::box(std::to_string(i), size(rng), size(rng), top(rng), {x(rng), y(rng), yaw(rng)}));
    const TimedMap map(floorMap(3, 3), obstacles);
    PlanningProblem problem = problemOn(map, robot, {0.25, 1.5, 0}, {2.75, 1.5});
    PlannerOptions options;
    options.termination = Termination::expansionCount(2'000'000);
    options.anytime = false;
    options.weight = 2.5;
    const Plan plan = FootstepPlanner(options).plan(problem);
    if (plan.status == PlanStatus::Invalid) continue;  // an obstacle on the start or goal
    ++plans;
    Foothold stance = problem.start.stanceFoot(), from = problem.start.swingFoot();
    for (const PlannedStep& step : plan.steps) {
      INFO("trial " << trial << ", step " << steps);
      const Polygon sole = transformed(robot.sole(), step.foothold.pose);
      REQUIRE(occupiedUnder(map.terrain(), sole) == 0);
      REQUIRE(swingIntrusion(map.terrain(), robot, step, from) <= 0.02);  // the sole rests on a variance-limited foothold
      CHECK(std::abs(step.foothold.z - stance.z) <= robot.max_step_up + 1e-9);
      step_overs += step.steps_over;
      from = stance, stance = step.foothold;
      ++steps;
    }
  }
  CHECK(plans >= 8);
  CHECK(steps > 100);
  CHECK(step_overs > 0);
}

TEST_CASE("A* finds the optimal plan that exhaustive search finds", "[planner]") {
  robots::RobotModel robot = testRobot();
  robot.actions = {{0.1, 0.2, 0}, {0.25, 0.2, 0}, {0, 0.28, 0}, {0.1, 0.2, 0.6}, {0.15, 0.2, -0.4}};
  // A low keep-out strip (steppable over, never onto) across part of the way.
  const TimedMap map(floorMap(1.6, 1.4), {Obstacle::box("strip", 0.04, 0.3, 0.0, {0.75, 0.55, 0})});
  // Each heuristic (the grid one with its heading, step-count and midpoint bounds),
  // for a goal of the last foot and one of both feet.
  const auto [kind, both_feet] = GENERATE(std::pair{HeuristicKind::Euclidean, false}, std::pair{HeuristicKind::Dijkstra, false},
                                          std::pair{HeuristicKind::Euclidean, true}, std::pair{HeuristicKind::Dijkstra, true});
  PlanningProblem problem = problemOn(map, robot, {0.3, 0.6, 0}, {0.95, 0.75});
  problem.goal.both_feet = both_feet;
  PlannerOptions options;
  options.anytime = false;
  options.weight = 1;
  options.heuristic.kind = kind;
  options.termination = Termination::expansionCount(5'000'000);
  const FootstepPlanner planner(options);
  const Plan plan = planner.plan(problem);
  INFO("heuristic " << (kind == HeuristicKind::Dijkstra ? "dijkstra" : "euclidean") << ", both feet " << both_feet);
  REQUIRE(plan.status == PlanStatus::Reached);
  const int depth_limit = both_feet ? 8 : 7;  // bounds the exhaustive search below
  REQUIRE(int(plan.steps.size()) <= depth_limit);

  const StepChecker checker(robot, map);
  double best = std::numeric_limits<double>::infinity();
  std::function<void(const Foothold&, const Foothold&, double, double, int)> explore =
      [&](const Foothold& stance, const Foothold& from, double t, double cost, int depth) {
        if (cost >= best) return;
        if (depth > 0 && problem.goal.reachedBy(stance, from)) {
          best = cost;
          return;
        }
        if (depth == depth_limit) return;
        const Foot swing = robots::other(stance.foot);
        for (const auto& a : robot.actions) {
          const Pose2 landing = planner.snap(stance.pose.compose(a.forSwing(swing)));
          const StepVerdict v = checker.step(stance, from, landing, t);
          if (v.ok) explore({swing, landing, v.z}, stance, t + v.duration, cost + planner.actionCost(robot, a), depth + 1);
        }
      };
  explore(problem.start.stanceFoot(), problem.start.swingFoot(), 0, 0, 0);
  CHECK(plan.cost == Approx(best).epsilon(1e-9));
  CHECK(plan.suboptimality_bound == Approx(1.0));
}

TEST_CASE("the cost-to-go bounds never exceed what random walks cost", "[planner]") {
  // Random snapped walks: whatever distance a walk brings a foot or the feet's
  // midpoint, the bounds of that distance stay within the walk's cost. Half the walks
  // start standing (the step that led there unknown), half after a first step.
  for (const robots::RobotModel& robot : {testRobot(), robots::loadRobot(robots::robotFile("hrp2"))}) {
    const FootstepPlanner planner;
    const StepProgress progress = planner.progress(robot);
    std::mt19937 rng(11);
    std::uniform_int_distribution<std::size_t> pick(0, robot.actions.size() - 1);
    const auto stepFrom = [&](const Foothold& stance, std::size_t a) {
      const Foot swing = robots::other(stance.foot);
      return Foothold{swing, planner.snap(stance.pose.compose(robot.actions[a].forSwing(swing))), 0};
    };
    for (int walk = 0; walk < 400; ++walk) {
      Foothold stance{Foot::Right, {0, 0, 0.3}, 0}, from{Foot::Left, Pose2{0, 0, 0.3}.compose({0, robot.stance_width, 0}), 0};
      int led_here = -1;
      if (walk % 2) {
        led_here = int(pick(rng));
        from = stance, stance = stepFrom(stance, std::size_t(led_here));
      }
      const Eigen::Vector2d start_midpoint = (stance.pose.position() + from.pose.position()) / 2;
      const Eigen::Vector2d start_foot = stance.pose.position();
      double cost = 0;
      for (int step = 1; step <= 12; ++step) {
        const std::size_t a = pick(rng);
        cost += planner.actionCost(robot, robot.actions[a]);
        from = stance, stance = stepFrom(stance, a);
        const double midpoint = ((stance.pose.position() + from.pose.position()) / 2 - start_midpoint).norm();
        INFO(robot.name << ", walk " << walk << ", step " << step);
        REQUIRE(progress.midpointCost(midpoint, led_here) <= cost + 1e-9);
        REQUIRE(progress.cost((stance.pose.position() - start_foot).norm()) <= cost + 1e-9);
      }
    }
  }
}

TEST_CASE("the budget ends the search with the best partial plan", "[planner]") {
  const robots::RobotModel robot = testRobot();
  const TimedMap map(floorMap(8, 8, 0.02), {Obstacle::box("wall", 0.05, 2.5, 1.0, {4, 4, 0})});
  PlanningProblem problem = problemOn(map, robot, {0.5, 4, 0}, {7.5, 4});
  PlannerOptions options;
  options.termination = Termination::expansionCount(200);
  const Plan plan = FootstepPlanner(options).plan(problem);
  REQUIRE(plan.status == PlanStatus::Partial);
  CHECK(plan.expansions == 200);
  CHECK(plan.reason == "the budget (200 expansions) ended before the goal was reached");
  REQUIRE_FALSE(plan.steps.empty());
  const double start_distance = (problem.start.stanceFoot().pose.position() - problem.goal.position).norm();
  CHECK((plan.steps.back().foothold.pose.position() - problem.goal.position).norm() < start_distance - 0.3);

  // A wall clock that has run out by the first look at it (every 16th expansion):
  // whatever the machine's load, the search stops there.
  options.termination = Termination::either(1e-9, 5'000'000);
  const Plan timed = FootstepPlanner(options).plan(problem);
  CHECK(timed.status == PlanStatus::Partial);
  CHECK(timed.expansions == 15);
  CHECK_THAT(timed.reason, Catch::Contains("1e-09 s of wall clock or 5000000 expansions"));
}

// A plan along an open 4 m x 2 m floor by weighted A* (no anytime), to replan from.
struct OpenFloorPlan {
  explicit OpenFloorPlan(PlannerOptions options = {}) : planner([&] {
    options.anytime = false;
    options.weight = 2;
    return options;
  }()) {
    problem = problemOn(open, robot, {0.3, 1, 0}, {3.5, 1});
    first = planner.plan(problem);
    INFO(name(first.status) << " " << first.reason << " expansions " << first.expansions << " in " << first.planning_ms << " ms, steps " << first.steps.size());
    REQUIRE(first.status == PlanStatus::Reached);
    REQUIRE(first.steps.size() > 10);
  }
  const robots::RobotModel robot = testRobot();
  const TimedMap open{floorMap(4, 2), {}};
  PlanningProblem problem;
  FootstepPlanner planner;
  Plan first;
};

TEST_CASE("replanning keeps a valid plan and resumes after an invalidating change", "[planner]") {
  const OpenFloorPlan floor;
  const robots::RobotModel& robot = floor.robot;
  const PlanningProblem& problem = floor.problem;
  const FootstepPlanner& planner = floor.planner;
  const Plan& first = floor.first;

  // Execute the first step, then replan on the same map: the rest is kept as it is.
  Plan rest = first;
  rest.steps.erase(rest.steps.begin());
  PlanningProblem next = problem;
  (problem.start.next_swing == Foot::Left ? next.start.left : next.start.right) = first.steps[0].foothold;
  next.start.next_swing = robots::other(problem.start.next_swing);
  next.start.time = first.steps[0].start_time + first.steps[0].duration;
  const Plan kept = planner.replan(next, rest);
  CHECK(kept.reused);
  REQUIRE(kept.steps.size() == rest.steps.size());
  for (std::size_t i = 0; i < kept.steps.size(); ++i) {
    CHECK(kept.steps[i].foothold.pose.x == rest.steps[i].foothold.pose.x);
    CHECK(kept.steps[i].foothold.pose.y == rest.steps[i].foothold.pose.y);
  }

  // A box dropped onto step 6 of the rest invalidates it: the first 6 steps are seeded.
  const Pose2 blocked = rest.steps[6].foothold.pose;
  const TimedMap changed(floorMap(4, 2), {Obstacle::box("dropped", 0.12, 0.12, 0.5, {blocked.x, blocked.y, 0})});
  next.map = &changed;
  const Plan resumed = planner.replan(next, rest);
  CHECK_FALSE(resumed.reused);
  CHECK(resumed.reused_prefix == 6);
  REQUIRE(resumed.status == PlanStatus::Reached);
  for (const PlannedStep& s : resumed.steps) CHECK(occupiedUnder(changed.terrain(), transformed(robot.sole(), s.foothold.pose)) == 0);
}

TEST_CASE("plan reuse checks the steps within the reuse horizon and keeps later ones as planned", "[planner]") {
  PlannerOptions options;
  options.reuse_horizon = 2.0;
  OpenFloorPlan floor(options);
  PlanningProblem& problem = floor.problem;
  const FootstepPlanner& planner = floor.planner;
  const Plan& first = floor.first;
  auto blocking = [&](std::size_t i) {
    const Pose2 at = first.steps[i].foothold.pose;
    return TimedMap(floorMap(4, 2), {Obstacle::box("dropped", 0.12, 0.12, 0.5, {at.x, at.y, 0})});
  };
  // A box on a step that starts beyond 2 s is left for later: the plan is kept.
  std::size_t late = 0;
  while (first.steps[late].start_time - problem.start.time <= 2.0) ++late;
  const TimedMap far = blocking(late + 1);
  problem.map = &far;
  CHECK(planner.replan(problem, first).reused);
  // One on a step within 2 s breaks it there.
  const TimedMap near = blocking(1);
  problem.map = &near;
  const Plan replanned = planner.replan(problem, first);
  CHECK_FALSE(replanned.reused);
  CHECK(replanned.reused_prefix == 1);
  CHECK_THROWS_WITH(FootstepPlanner([] {
                      PlannerOptions bad;
                      bad.reuse_horizon = 0;
                      return bad;
                    }()),
                    Catch::Contains("reuse_horizon"));
}

TEST_CASE("a plan is checked for reuse in the problem's check map, and planned in its map", "[planner]") {
  OpenFloorPlan floor;
  const robots::RobotModel& robot = floor.robot;
  PlanningProblem& problem = floor.problem;
  const FootstepPlanner& planner = floor.planner;
  const Plan& first = floor.first;
  // A marker beside step 4's sole: its estimate grown by a margin covers the sole, the
  // estimate itself does not.
  const Pose2 beside = first.steps[4].foothold.pose.compose({0, 0.13, 0});
  const TimedMap estimate(floorMap(4, 2), {Obstacle::box("marker", 0.1, 0.05, 0.01, beside)});
  const TimedMap grown(floorMap(4, 2), {Obstacle::box("marker", 0.1, 0.05 + 0.04, 0.01, beside)});
  problem.map = &grown;
  problem.check_map = &estimate;
  const Plan kept = planner.replan(problem, first);
  CHECK(kept.reused);
  CHECK(kept.steps.size() == first.steps.size());
  // Without the check map the grown marker breaks the plan at that step, and the new
  // plan keeps its soles off the grown marker.
  problem.check_map = nullptr;
  const Plan replanned = planner.replan(problem, first);
  CHECK_FALSE(replanned.reused);
  CHECK(replanned.reused_prefix == 4);
  REQUIRE(replanned.status == PlanStatus::Reached);
  for (const PlannedStep& s : replanned.steps) CHECK(occupiedUnder(grown.terrain(), transformed(robot.sole(), s.foothold.pose)) == 0);
}

TEST_CASE("steps are checked against moving obstacles at their own times", "[planner]") {
  const robots::RobotModel robot = testRobot();
  // A gate 1.2 m long turning clockwise about a pivot on the corridor's wall: it
  // crosses the robot's line (y = 1) from t = 3.0 s to 5.35 s, when a straight walk
  // would be in the middle of it.
  Obstacle gate = Obstacle::polygon("gate", {{0, -0.04}, {1.2, -0.04}, {1.2, 0.04}, {0, 0.04}}, 0.6, {1.5, 0.0, 3.66});
  gate.angular_velocity = -0.5;
  const TimedMap map(floorMap(3, 2), {gate});
  PlanningProblem problem = problemOn(map, robot, {0.3, 1.0, 0}, {2.7, 1.0});
  PlannerOptions options;
  options.anytime = false;
  options.weight = 2;
  options.termination = Termination::expansionCount(2'000'000);
  const Plan plan = FootstepPlanner(options).plan(problem);
  INFO(name(plan.status) << ": " << plan.reason << ", " << plan.expansions << " expansions, " << plan.steps.size() << " steps");
  REQUIRE(plan.status == PlanStatus::Reached);
  for (const PlannedStep& s : plan.steps) {
    const double landed = s.start_time + s.duration;
    for (double t = landed; t <= landed + robot.step_duration; t += 0.02)
      REQUIRE_FALSE(map.at(t).movingContact(transformed(robot.sole(), s.foothold.pose)));
  }
  // The same route planned as if the gate stood still is not safe in time.
  Obstacle frozen = gate;
  frozen.angular_velocity = 0;
  const TimedMap still(floorMap(3, 2), {frozen});
  PlanningProblem naive = problem;
  naive.map = &still;
  const Plan blind = FootstepPlanner(options).plan(naive);
  REQUIRE(blind.status == PlanStatus::Reached);
  bool unsafe = false;
  for (const PlannedStep& s : blind.steps)
    for (double t = s.start_time + s.duration; t <= s.start_time + s.duration + robot.step_duration; t += 0.02)
      unsafe = unsafe || map.at(t).movingContact(transformed(robot.sole(), s.foothold.pose));
  CHECK(unsafe);
}

TEST_CASE("moving-obstacle checks never pass a contact and refuse only within their margin", "[planner]") {
  robots::RobotModel robot = testRobot();
  robot.leg_clearance = 0.1;  // the swing clears the 2 cm bars; feet must not be under them
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0, 1);
  int passed = 0, refused = 0;
  for (int trial = 0; trial < 60; ++trial) {
    // Two low bars, spinning, and one of them also sliding, on a 3 x 2 m floor.
    Obstacle blade = Obstacle::box("blade", 0.6, 0.03 + 0.05 * unit(rng), 0.02, {1.5, 1.0, 6 * unit(rng)});
    blade.angular_velocity = (unit(rng) < 0.5 ? -1 : 1) * (0.3 + 0.7 * unit(rng));
    Obstacle slider = Obstacle::box("slider", 0.3, 0.05, 0.02, {0.5 + 2 * unit(rng), 0.3 + 1.4 * unit(rng), 6 * unit(rng)});
    slider.velocity = {0.4 * (unit(rng) - 0.5), 0.4 * (unit(rng) - 0.5)}, slider.angular_velocity = unit(rng) - 0.5;
    const TimedMap map(floorMap(3, 2), {blade, slider});
    // A time margin in a third of the trials, a spread growing from t = 1 s in another.
    const double margin = trial % 3 == 0 ? 0.1 : 0.0;
    const CheckMargins margins{margin, trial % 3 == 1 ? 0.01 : 0.0, 0.03, 1.0};
    const StepChecker checker(robot, map, nullptr, margins);
    // Every action from one stance, as a search expands it (the stance's clearance is kept).
    const Pose2 at{0.9 + 1.2 * unit(rng), 0.4 + 1.2 * unit(rng), 6 * unit(rng)};
    const Foothold stance{robots::Foot::Right, at, 0};
    const Foothold from{robots::Foot::Left, at.compose({0, robot.stance_width, 0}), 0};
    const double start = 4 * unit(rng);
    for (const robots::StepAction& action : robot.actions) {
      const Pose2 landing = at.compose({action.x, action.y, action.yaw});
      const StepVerdict v = checker.step(stance, from, landing, start);
      // Contacts by dense sampling (1 ms: under 1 mm of travel), of the soles as they
      // are and as grown by the checker's margin (and a millimetre), and by the
      // spread then: all of it for a refusal, for a pass what the grown sole's sharp
      // corners (sqrt 2 further out) cannot overstate.
      auto contact = [&](const Pose2& sole, double t0, double t1, double grow, double spread_share) {
        const Polygon placed = transformed(robot.sole(), sole);
        for (double t = t0 - margin; t <= t1 + margin; t += 0.001)
          if (map.at(t).movingContact(grown(placed, grow + spread_share * margins.spreadAt(t)))) return true;
        return false;
      };
      const double pass_share = 1 / std::numbers::sqrt2;
      const double length = std::hypot(landing.x - from.pose.x, landing.y - from.pose.y);
      const double arrival = start + robot.step_duration + robot.slow_per_metre * std::max(0.0, length - robot.nominal_step_length);
      if (v.ok) {
        ++passed;
        REQUIRE(v.duration == Approx(arrival - start));
        CHECK_FALSE(contact(at, start, arrival, 0, pass_share));
        CHECK_FALSE(contact(landing, arrival, arrival + robot.step_duration, 0, pass_share));
      } else if (std::string(v.reason).find("moving") != std::string::npos) {
        ++refused;
        INFO(v.reason);
        CHECK((contact(at, start, arrival, kMovingMargin + 0.002, 1) ||
               contact(landing, arrival, arrival + robot.step_duration, kMovingMargin + 0.002, 1)));
      }
    }
  }
  // Both verdicts are common, so both checks above were tried.
  CHECK(passed > 100);
  CHECK(refused > 100);
}

TEST_CASE("a trusted start steps on when a blade has just passed its stance foot", "[planner]") {
  const robots::RobotModel robot = testRobot();
  PlanningProblem problem;
  problem.robot = &robot;
  problem.start = Stance::standing({0.5, 1.0, 0}, robot.stance_width);  // the right foot stays down first
  problem.goal.position = {2.5, 1.0}, problem.goal.tolerance = 0.1;
  // A bar turning anticlockwise about (0.5, 0.45), its upper arm just past the right
  // sole: 2 cm clear of it, inside the 4 cm the checks grow regions by, and moving away.
  const Polygon sole = transformed(robot.sole(), problem.start.stanceFoot().pose);
  double yaw = std::numbers::pi / 2;
  while (separation(transformed(rectangle(0.6, 0.03), {0.5, 0.45, yaw}), sole) < 0.02) yaw += 0.001;
  Obstacle bar = Obstacle::box("bar", 0.6, 0.03, 0.3, {0.5, 0.45, yaw});
  bar.angular_velocity = 0.5;
  const TimedMap map(floorMap(3, 2), {bar});
  problem.map = &map;
  PlannerOptions options;
  options.termination = Termination::expansionCount(2'000'000);
  // Checked strictly, the start itself is refused.
  const Plan strict = FootstepPlanner(options).plan(problem);
  CHECK(strict.status == PlanStatus::Invalid);
  CHECK_THAT(strict.reason, Catch::Contains("right foot is in a moving obstacle's way"));
  // Trusted, as perceived starts are, the robot steps on, and the step is safe: the bar
  // never meets the stance sole during it.
  options.trust_start = true;
  const Plan trusted = FootstepPlanner(options).plan(problem);
  INFO(name(trusted.status) << ": " << trusted.reason);
  REQUIRE_FALSE(trusted.steps.empty());
  const PlannedStep& first = trusted.steps.front();
  for (double t = 0; t <= first.duration; t += 0.001) REQUIRE_FALSE(map.at(t).movingContact(sole));
}

TEST_CASE("with no safe step left, the escape step lands where a blade comes last", "[planner]") {
  const robots::RobotModel robot = testRobot();
  PlanningProblem problem;
  problem.robot = &robot;
  problem.start = Stance::standing({1.0, 1.0, 0}, robot.stance_width);  // the left foot swings first
  problem.goal.position = {2.5, 1.0}, problem.goal.tolerance = 0.1;
  // A bar turning anticlockwise about a hub just right of the feet, its arm 0.3 rad
  // short of them: it sweeps both feet within a second, and every landing within reach.
  Obstacle bar = Obstacle::box("bar", 0.9, 0.04, 0.02, {1.0, 0.6, std::numbers::pi / 2 - 0.5});  // low: swung over
  bar.angular_velocity = 1.0;
  const TimedMap map(floorMap(3, 2), {bar});
  problem.map = &map;
  PlannerOptions options;
  options.trust_start = true;
  const FootstepPlanner planner(options);
  const std::optional<PlannedStep> escape = planner.escape(problem);
  REQUIRE(escape);
  // Its landing stays clear longest of all the steps, by dense sampling (2 ms), and
  // longer than the swing foot would where it stands.
  auto clearFor = [&](const Pose2& pose, double from) {
    const Polygon sole = grown(transformed(robot.sole(), pose), kMovingMargin);
    double t = from;
    while (t < from + 3 && !map.at(t).movingContact(sole)) t += 0.002;
    return t - from;
  };
  const double escaped = clearFor(escape->foothold.pose, escape->start_time + escape->duration);
  const StepChecker checker(robot, map);
  for (const robots::StepAction& action : robot.actions) {
    const Pose2 landing = planner.snap(problem.start.stanceFoot().pose.compose(action.forSwing(problem.start.next_swing)));
    const StepVerdict v = checker.step(problem.start.stanceFoot(), problem.start.swingFoot(), landing, 0, {false, 0.0});
    if (v.ok) CHECK(clearFor(landing, v.duration) <= escaped + 0.1);  // within the checker's sampling
  }
  CHECK(escaped > clearFor(problem.start.swingFoot().pose, 0) + 0.2);
  CHECK_THROWS_WITH(planner.escape(problem, 0), Catch::Contains("horizon"));
}

TEST_CASE("a time margin keeps feet clear of a moving obstacle before and after they need the floor", "[planner]") {
  const robots::RobotModel robot = testRobot();
  // A box sliding along y = 1 at 1 m/s; its front edge reaches the sole's back edge
  // at about t = 1.1 s.
  Obstacle cart = Obstacle::box("cart", 0.1, 0.1, 0.3, {0.0, 1.0, 0});
  cart.velocity = {1.0, 0.0};
  const TimedMap map(floorMap(3, 2), {cart});
  const Pose2 sole{1.2 + robot.foot_length / 2 + kMovingMargin, 1.0, 0};
  // Standing there for the first second is safe; with 0.2 s of margin it is not.
  CHECK(StepChecker(robot, map).foothold(sole, 0.0, 1.0).ok);
  CHECK_FALSE(StepChecker(robot, map, nullptr, {.time = 0.2}).foothold(sole, 0.0, 1.0).ok);
  // Nor, with the margin, just after the cart has gone by (it leaves the sole at 0.44 s).
  const Pose2 behind{0.2, 1.0, 0};
  CHECK(StepChecker(robot, map).foothold(behind, 0.6, 1.0).ok);
  CHECK_FALSE(StepChecker(robot, map, nullptr, {.time = 0.2}).foothold(behind, 0.6, 1.0).ok);
  CHECK_THROWS_WITH(StepChecker(robot, map, nullptr, {.time = -0.1}), Catch::Contains("time_margin"));
}

TEST_CASE("a spread keeps feet further from moving obstacles the further ahead they are predicted", "[planner]") {
  const robots::RobotModel robot = testRobot();
  // The cart of the time margin's case passes 3 cm beside a sole, past the 4 cm the
  // checks grow it by, from about t = 0.95 s to t = 1.45 s.
  Obstacle cart = Obstacle::box("cart", 0.1, 0.1, 0.3, {0.0, 1.0, 0});
  cart.velocity = {1.0, 0.0};
  const TimedMap map(floorMap(3, 2), {cart});
  const Pose2 sole{1.2, 1.0 + 0.1 + robot.foot_width / 2 + kMovingMargin + 0.03, 0};
  CHECK(StepChecker(robot, map).foothold(sole, 0.0, 3.0).ok);
  // 4 cm a second from t = 0: 3.8 cm when the cart comes.
  CHECK_FALSE(StepChecker(robot, map, nullptr, {.spread_rate = 0.04, .spread_max = 0.1}).foothold(sole, 0.0, 3.0).ok);
  // Capped at 2 cm, or predicted from t = 1 s (under 2 cm until it has gone), it stays clear.
  CHECK(StepChecker(robot, map, nullptr, {.spread_rate = 0.04, .spread_max = 0.02}).foothold(sole, 0.0, 3.0).ok);
  CHECK(StepChecker(robot, map, nullptr, {.spread_rate = 0.04, .spread_max = 0.1, .from = 1.0}).foothold(sole, 0.0, 3.0).ok);
  // A haven keeps clear of the most the spread can grow to.
  Obstacle blade = Obstacle::box("blade", 0.5, 0.03, 0.02, {1.0, 1.0, 0});
  blade.angular_velocity = 1.0;
  const TimedMap spinning(floorMap(3, 2), {blade});
  const Pose2 left{1.0, 1.0 + 0.5 + robot.foot_width / 2 + kMovingMargin + 0.03, 0}, right{1.0, left.y + robot.stance_width, 0};
  CHECK(StepChecker(robot, spinning).haven(left, right, 0.0));
  CHECK_FALSE(StepChecker(robot, spinning, nullptr, {.spread_rate = 0.01, .spread_max = 0.04}).haven(left, right, 0.0));
  // A plan that keeps to havens: a step along beside the blade's circle does; one
  // into the circle, or any plan from inside it, does not.
  const StepChecker checker(robot, spinning);
  const Stance beside{{Foot::Left, left}, {Foot::Right, right}, Foot::Left, 0.0};
  auto stepTo = [](Foot foot, const Pose2& pose, double start) { return PlannedStep{{foot, pose}, 0, start, 0.8, {}}; };
  CHECK(checker.keepsToHavens(beside, {stepTo(Foot::Left, {left.x + 0.2, left.y, 0}, 0.0), stepTo(Foot::Right, {right.x + 0.2, right.y, 0}, 0.8)}));
  CHECK_FALSE(checker.keepsToHavens(beside, {stepTo(Foot::Left, {left.x + 0.2, left.y - 0.1, 0}, 0.0)}));
  Stance inside = beside;
  inside.left.pose.y -= 0.1;
  CHECK_FALSE(checker.keepsToHavens(inside, {}));
  CHECK_THROWS_WITH(StepChecker(robot, map, nullptr, {.spread_rate = -1}), Catch::Contains("spread_rate"));
  CHECK_THROWS_WITH(StepChecker(robot, map, nullptr, {.spread_max = NAN}), Catch::Contains("spread_max"));
}

TEST_CASE("the anytime search reports a bound its cost keeps", "[planner]") {
  robots::RobotModel robot = testRobot();
  robot.actions = {{0.1, 0.2, 0}, {0.25, 0.2, 0}, {0, 0.28, 0}, {0.1, 0.2, 0.6}, {0.15, 0.2, -0.4}};
  const TimedMap map(floorMap(2, 1.6), {Obstacle::box("wall", 0.05, 0.3, 1.0, {1, 0.8, 0})});
  PlanningProblem problem = problemOn(map, robot, {0.4, 0.8, 0}, {1.6, 0.8});
  PlannerOptions options;
  options.anytime = false;
  options.weight = 1;
  options.lattice = 0.04;  // coarse, so that plain A* finishes quickly
  options.heuristic.kind = HeuristicKind::Euclidean;
  options.termination = Termination::expansionCount(5'000'000);
  const Plan optimal = FootstepPlanner(options).plan(problem);
  REQUIRE(optimal.status == PlanStatus::Reached);
  options.anytime = true;
  const Plan anytime = FootstepPlanner(options).plan(problem);
  REQUIRE(anytime.status == PlanStatus::Reached);
  CHECK(anytime.weight == Approx(1.0));
  // Validity depends a little on the path (the swing starts where the foot was), so
  // searches in another order may differ by a hair.
  CHECK(anytime.cost == Approx(optimal.cost).epsilon(0.01));
  options.termination = Termination::expansionCount(2'000);
  const Plan rushed = FootstepPlanner(options).plan(problem);
  if (rushed.status == PlanStatus::Reached) CHECK(rushed.cost <= rushed.suboptimality_bound * optimal.cost + 1e-9);
}

TEST_CASE("joystick mode side-steps towards the commanded direction", "[planner]") {
  const robots::RobotModel robot = testRobot();
  const FootstepPlanner planner;
  const TimedMap open(floorMap(2, 2), {});
  PlanningProblem problem = problemOn(open, robot, {0.5, 1, 0}, {1.5, 1});
  const auto ahead = planner.joystick(problem, {0.25, 0, 0});
  REQUIRE(ahead);
  CHECK(ahead->foothold.pose.x == Approx(0.75).margin(0.011));
  // A box right ahead of the left foot: the nearest safe step is a shorter one.
  const TimedMap blocked(floorMap(2, 2), {Obstacle::box("box", 0.1, 0.1, 0.5, {0.8, 1.1, 0})});
  problem.map = &blocked;
  const auto around = planner.joystick(problem, {0.25, 0, 0});
  REQUIRE(around);
  CHECK(occupiedUnder(blocked.terrain(), transformed(robot.sole(), around->foothold.pose)) == 0);
  CHECK(around->foothold.pose.x < 0.75);
}

TEST_CASE("bad problems get a reason, never a silent empty plan", "[planner]") {
  const robots::RobotModel robot = testRobot();
  const TimedMap map(floorMap(2, 2), {Obstacle::box("box", 0.2, 0.2, 0.3, {1.5, 1.5, 0})});
  const FootstepPlanner planner;
  PlanningProblem p = problemOn(map, robot, {0.5, 1, 0}, {1.5, 1.5});
  Plan plan = planner.plan(p);
  CHECK(plan.status == PlanStatus::Invalid);
  CHECK(plan.reason == "no plan: the goal lies in an obstacle");
  p.goal.position = {2.5, 1};
  CHECK(planner.plan(p).reason == "no plan: the goal lies off the map");
  p = problemOn(map, robot, {1.5, 1.5, 0}, {0.5, 0.5});
  CHECK(planner.plan(p).reason == "no plan: the start's left foot is on an obstacle");
  p = problemOn(map, robot, {0.5, 1, 0}, {0.5, 0.5});
  p.start.left.pose.x = std::numeric_limits<double>::quiet_NaN();
  CHECK(planner.plan(p).reason == "no plan: the start's left foot pose is not finite");
  // A goal walled in: the search runs out of states.
  const TimedMap walled(floorMap(2, 2), {Obstacle::box("n", 0.5, 0.05, 1, {1.5, 1.9, 0}), Obstacle::box("s", 0.5, 0.05, 1, {1.5, 1.1, 0}),
                                         Obstacle::box("w", 0.05, 0.5, 1, {1.05, 1.5, 0}), Obstacle::box("e", 0.05, 0.5, 1, {1.95, 1.5, 0})});
  p = problemOn(walled, robot, {0.4, 0.4, 0}, {1.5, 1.5});
  plan = planner.plan(p);
  CHECK(plan.status == PlanStatus::Unreachable);
  CHECK(plan.reason == "no plan: no sequence of safe steps reaches the goal");
  // Facing a wall with forward steps only: every step is refused, and the reason says why.
  robots::RobotModel forward = robot;
  forward.actions = {{0.1, 0.2, 0}, {0.2, 0.2, 0}, {0.25, 0.2, 0}};
  const TimedMap wall(floorMap(2, 2), {Obstacle::box("wall", 0.25, 0.8, 1, {1.37, 1.0, 0})});
  p = problemOn(wall, forward, {1.0, 1.0, 0}, {1.0, 0.2});
  plan = planner.plan(p);
  CHECK(plan.status == PlanStatus::Unreachable);
  CHECK(plan.reason == "no plan: every step from the start is refused: 3 on an obstacle");
  robots::RobotModel legless = robot;
  legless.actions.clear();
  p.robot = &legless;
  CHECK_THROWS_WITH(planner.plan(p), Catch::Contains("actions: is empty"));
  PlannerOptions no_time;
  no_time.termination.seconds = 0;
  CHECK_THROWS_WITH(FootstepPlanner(no_time), Catch::Contains("footstep planner: termination: the wall-clock budget must be positive"));
  PlannerOptions unbounded;
  unbounded.termination = {Termination::kNoClock, Termination::kNoCount};
  CHECK_THROWS_WITH(FootstepPlanner(unbounded), Catch::Contains("needs a wall-clock budget, an expansion count or both"));
}

TEST_CASE("cost terms steer the plan: a costly map layer is walked around", "[planner]") {
  const robots::RobotModel robot = testRobot();
  GridMap m = floorMap(3, 2);
  GridMap::Layer& mud = m.add("mud", 0.0f);
  for (int r = 70; r < 130; ++r)  // y in [0.7, 1.3)
    for (int c = 100; c < 200; ++c) mud(r, c) = 1.0f;  // x in [1, 2)
  const TimedMap map(std::move(m), {});
  PlanningProblem problem = problemOn(map, robot, {0.3, 1.0, 0}, {2.7, 1.0});
  PlannerOptions options;
  options.anytime = false;
  options.weight = 1.5;
  options.termination = Termination::expansionCount(2'000'000);
  auto inMud = [&](const Plan& plan) {  // soles' worth of mud stepped on
    double mud_steps = 0;
    for (const PlannedStep& s : plan.steps) mud_steps += map.at(0).meanOf("mud", transformed(robot.sole(), s.foothold.pose));
    return mud_steps;
  };
  const Plan straight = FootstepPlanner(options).plan(problem);
  REQUIRE(straight.status == PlanStatus::Reached);
  CHECK(inMud(straight) > 3);
  problem.costs.push_back(std::make_shared<LayerCost>("mud", 5.0, robot.sole()));
  const Plan around = FootstepPlanner(options).plan(problem);
  REQUIRE(around.status == PlanStatus::Reached);
  CHECK(inMud(around) < 0.5);
  CHECK(around.steps.size() > straight.steps.size());
}

TEST_CASE("a ground margin keeps footholds clear of a step's edge by that much", "[footstep]") {
  const robots::RobotModel robot = testRobot();  // a 20 x 10 cm sole
  GridMap ground = floorMap(2, 1);
  ground.layer(kHeight).rightCols(ground.geometry().cols - 100).setConstant(0.1f);  // a tread from x = 1 m
  const TimedMap map(ground, {});
  // The landing sole ends 1.5 cm short of the edge, then 1.5 cm past it on the tread.
  for (const double toe_gap : {0.015, -0.015}) {
    const double x = toe_gap > 0 ? 1.0 - toe_gap - 0.1 : 1.0 - toe_gap + 0.1;
    INFO("the sole " << std::abs(toe_gap) * 100 << " cm " << (toe_gap > 0 ? "before" : "past") << " the edge");
    CHECK(StepChecker(robot, map).foothold({x, 0.4, 0}, 0, 1).ok);
    CHECK(StepChecker(robot, map, nullptr, CheckMargins{.ground = 0.01}).foothold({x, 0.4, 0}, 0, 1).ok);
    const StepVerdict v = StepChecker(robot, map, nullptr, CheckMargins{.ground = 0.02}).foothold({x, 0.4, 0}, 0, 1);
    CHECK_FALSE(v.ok);
    CHECK(std::string(v.reason) == "on uneven ground");
  }
  CHECK_THROWS_WITH(StepChecker(robot, map, nullptr, CheckMargins{.ground = -0.01}), Catch::Contains("ground_margin"));
  PlannerOptions bad;
  bad.ground_margin = 0.5;
  CHECK_THROWS_WITH(FootstepPlanner(bad), Catch::Contains("ground_margin"));
}

namespace {

// A torso cost over a band of the floor, and its exact per-cell bounds (a cell costs
// at least 8 only where the whole of it lies in the band).
class TorsoBand : public CostTerm {
 public:
  std::string name() const override { return "band"; }
  double cost(const Foothold& stance, const Foothold& step, const MapAtTime&) const override {
    return inBand((stance.pose.position() + step.pose.position()) / 2) ? 8 : 0;
  }
  std::optional<Eigen::MatrixXf> torsoCostBounds(const GridGeometry& grid, const GridMap&) const override {
    Eigen::MatrixXf b(grid.rows, grid.cols);
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.cols; ++c) {
        const Eigen::Vector2d lo = grid.origin + grid.resolution * Eigen::Vector2d(c, r);
        b(r, c) = inBand(lo) && inBand(lo + Eigen::Vector2d::Constant(grid.resolution * 0.999)) ? 8.0f : 0.0f;
      }
    return b;
  }

 private:
  static bool inBand(const Eigen::Vector2d& p) { return p.x() >= 1 && p.x() < 2 && p.y() < 1.3; }
};

}  // namespace

TEST_CASE("term bounds in the Dijkstra heuristic stay admissible and cut the search (thesis Fig. 8.16)", "[planner]") {
  const robots::RobotModel robot = testRobot();
  const TimedMap map(floorMap(3, 2), {});
  PlanningProblem problem = problemOn(map, robot, {0.3, 0.6, 0}, {2.7, 0.6});
  const auto band = std::make_shared<TorsoBand>();
  problem.costs.push_back(band);
  PlannerOptions options;
  options.anytime = false;
  options.weight = 1;
  options.termination = Termination::expansionCount(5'000'000);
  const Plan guided = FootstepPlanner(options).plan(problem);
  REQUIRE(guided.status == PlanStatus::Reached);

  // The same search without the bounds: the same (optimal) cost, more expansions.
  struct Unbounded : TorsoBand {
    std::optional<Eigen::MatrixXf> torsoCostBounds(const GridGeometry&, const GridMap&) const override { return std::nullopt; }
  };
  problem.costs = {std::make_shared<Unbounded>()};
  const Plan blind = FootstepPlanner(options).plan(problem);
  REQUIRE(blind.status == PlanStatus::Reached);
  CHECK(guided.cost == Approx(blind.cost).epsilon(1e-9));
  INFO("expansions: " << guided.expansions << " with the bounds, " << blind.expansions << " without");
  CHECK(guided.expansions < blind.expansions);

  // The bounds' part of the estimate at the start stays within what the plan pays.
  const FootstepPlanner planner(options);
  Heuristic h(map, problem.goal, planner.progress(robot), TerrainLimits{}, options.heuristic);
  const double without = h(problem.start.stanceFoot());
  const StepProgress p = planner.progress(robot);
  h.addTermBounds({*band->torsoCostBounds(h.grid(), map.terrain()), p.stride_max + p.stride_slack});
  const double with = h(problem.start.stanceFoot());
  CHECK(with > without);
  CHECK(with <= guided.cost);
  double band_paid = 0;
  Foothold stance = problem.start.stanceFoot();
  for (const PlannedStep& s : guided.steps) band_paid += band->cost(stance, s.foothold, map.at(0)), stance = s.foothold;
  CHECK(h.termCost(problem.start.stanceFoot().pose.position()) <= band_paid + 1e-9);
}

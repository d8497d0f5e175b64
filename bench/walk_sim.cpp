#include "bench/walk_sim.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>
#include <random>

#include "bench/step_judge.h"
#include "engine/core/error.h"
#include "engine/maps/scene_height_map.h"
#include "engine/render/scene.h"
#include "engine/maps/timed_map.h"
#include "planners/footstep/footstep_planner.h"
#include "planners/footstep/step_checker.h"

namespace sensable::bench {
namespace {

using planners::Foothold;
using planners::Plan;
using planners::PlanStatus;

// Per-run variation of the moving obstacles: speeds, directions, phases, how many.
std::vector<maps::Obstacle> randomised(const WalkScenario& s, int index) {
  std::vector<maps::Obstacle> out = s.obstacles;
  if (!s.randomise) return out;
  const Randomise& z = *s.randomise;
  std::mt19937 rng(z.seed + 7919u * unsigned(index));
  std::vector<std::size_t> moving;
  for (std::size_t i = 0; i < out.size(); ++i)
    if (out[i].moving()) moving.push_back(i);
  for (std::size_t i : moving) {
    maps::Obstacle& o = out[i];
    if (z.spin_max > 0) o.angular_velocity = std::copysign(std::uniform_real_distribution<double>(z.spin_min, z.spin_max)(rng), o.angular_velocity);
    if (z.reverse && std::bernoulli_distribution(0.5)(rng)) o.angular_velocity = -o.angular_velocity, o.velocity = -o.velocity;
    if (z.phase) o.pose.yaw = std::uniform_real_distribution<double>(-std::numbers::pi, std::numbers::pi)(rng);
  }
  if (z.keep_max > 0 && int(moving.size()) > z.keep_min) {
    std::shuffle(moving.begin(), moving.end(), rng);
    const int keep = std::uniform_int_distribution<int>(z.keep_min, std::min(z.keep_max, int(moving.size())))(rng);
    std::vector<std::size_t> drop(moving.begin() + keep, moving.end());
    std::sort(drop.rbegin(), drop.rend());
    for (std::size_t i : drop) out.erase(out.begin() + std::ptrdiff_t(i));
  }
  return out;
}

// What the planner believes: the truth, or (velocities unknown) every obstacle where
// it is now, standing still.
std::vector<maps::Obstacle> believed(const std::vector<maps::Obstacle>& truth, double now, bool velocities_known) {
  if (velocities_known) return truth;
  std::vector<maps::Obstacle> seen = truth;
  for (maps::Obstacle& o : seen) {
    o.pose = o.poseAt(now);
    o.velocity.setZero();
    o.angular_velocity = 0;
  }
  return seen;
}

// The thin strip between the two soles' centres: an obstacle under it is stepped over;
// one only under the swept hull is a corner cut.
maps::Polygon centreStrip(const Foothold& a, const Foothold& b) {
  const Eigen::Vector2d d = b.pose.position() - a.pose.position();
  const double length = d.norm();
  const maps::Pose2 mid{(a.pose.x + b.pose.x) / 2, (a.pose.y + b.pose.y) / 2, std::atan2(d.y(), d.x())};
  return maps::transformed(maps::rectangle(std::max(length / 2, 0.005), 0.01), mid);
}

// How far ahead perceived motion is held to account: maps from perception are
// compared, and plans rechecked, this many seconds ahead.
constexpr double kPerceivedHorizon = 4.0;

// The scenario's planner options, with `budget` if positive. A planner fed by
// perception trusts its start (see PlannerOptions::trust_start) and rechecks a kept
// plan only over the perceived horizon (reuse_horizon), and keeps the perception's
// ground margin; one fed the truth has exact predictions, and no spread to hedge them by.
planners::PlannerOptions optionsFor(const WalkScenario& s, double budget) {
  planners::PlannerOptions options = s.planner;
  options.termination = s.budget.termination(budget > 0 ? budget : s.budget.step);
  options.trust_start = s.perception.active();
  if (s.perception.active()) options.reuse_horizon = kPerceivedHorizon, options.ground_margin = s.perception.ground_margin;
  if (!s.perception.active()) options.moving_spread_rate = options.moving_spread_max = 0;
  return options;
}

// Whether newly perceived obstacles agree with those of the map in use: the same
// tracks, every outline corner within 5 mm now and over the next 4 s. Then the map
// is kept, and with it the plan made in it, rather than replanned for estimates that
// moved by noise alone.
bool agree(const std::vector<maps::Obstacle>& seen, const std::vector<maps::Obstacle>& used, double now) {
  constexpr double kTolerance = 0.005;
  if (seen.size() != used.size()) return false;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    const maps::Obstacle &a = seen[i], &b = used[i];
    if (a.name != b.name || a.pieces.size() != b.pieces.size()) return false;
    for (std::size_t k = 0; k < a.pieces.size(); ++k) {
      const maps::Polygon &pa = a.pieces[k].outline, &pb = b.pieces[k].outline;
      if (pa.size() != pb.size()) return false;
      for (double t = now; t <= now + kPerceivedHorizon; t += 0.5) {
        const maps::Pose2 at = a.poseAt(t), bt = b.poseAt(t);
        for (std::size_t v = 0; v < pa.size(); ++v)
          if ((at.apply(pa[v]) - bt.apply(pb[v])).norm() > kTolerance) return false;
      }
    }
  }
  return true;
}

// The map to plan in from perceived obstacles: each outline grown by `margin`, and
// the map's edge (a corridor's walls) moved in by as much (2 cm at least), as flat
// keep-out strips.
// A sole may come within the swing's sweep margin of the edge; the strips keep it
// `margin` further in, as a step is taken from where the feet really are.
std::vector<maps::Obstacle> planningObstacles(std::vector<maps::Obstacle> obstacles, double margin, const maps::GridMap& terrain) {
  for (maps::Obstacle& o : obstacles)
    for (maps::ObstaclePiece& piece : o.pieces) piece.outline = maps::grown(piece.outline, margin);
  if (margin <= 0) return obstacles;
  const Eigen::AlignedBox2d area(terrain.geometry().origin, terrain.geometry().extentMax());
  // At least 2 cm in from the edge: the feet stand up to 1.3 cm from where the camera
  // places them, and a gauntlet run whose 5 mm plan margin the inflated blades allow
  // swung a sole over the corridor's wall.
  constexpr double kEdgeMargin = 0.02;
  const double band = std::max(margin, kEdgeMargin) + planners::kSweepMargin;
  const Eigen::Vector2d half = area.sizes() / 2, centre = area.center();
  for (int axis = 0; axis < 2; ++axis)  // a strip along each side: x = min and max, then y
    for (const double side : {-1.0, 1.0}) {
      Eigen::Vector2d strip_half = half, strip_centre = centre;
      strip_half[axis] = band / 2, strip_centre[axis] += side * (half[axis] - band / 2);
      obstacles.push_back(maps::Obstacle::box("map edge", strip_half.x(), strip_half.y(), 0, {strip_centre.x(), strip_centre.y(), 0}));
    }
  return obstacles;
}

// A perceived floor map with its occupied cells grown by `margin` (a square of whole
// cells): planningObstacles' margin for maps of cells.
maps::GridMap dilatedOccupancy(maps::GridMap map, double margin) {
  const int k = int(std::ceil(margin / map.geometry().resolution - 1e-9));
  if (k <= 0 || !map.has(maps::kOccupancy)) return map;
  maps::GridMap::Layer& occupancy = map.layer(maps::kOccupancy);
  const maps::GridMap::Layer original = occupancy;
  maps::GridMap::Layer rows = original;  // separable: the maximum along rows, then along columns
  for (Eigen::Index r = 0; r < original.rows(); ++r)
    for (Eigen::Index c = 0; c < original.cols(); ++c) {
      const Eigen::Index lo = std::max<Eigen::Index>(0, c - k), hi = std::min<Eigen::Index>(original.cols() - 1, c + k);
      rows(r, c) = original.row(r).segment(lo, hi - lo + 1).maxCoeff();
    }
  for (Eigen::Index r = 0; r < original.rows(); ++r)
    for (Eigen::Index c = 0; c < original.cols(); ++c) {
      const Eigen::Index lo = std::max<Eigen::Index>(0, r - k), hi = std::min<Eigen::Index>(original.rows() - 1, r + k);
      occupancy(r, c) = rows.col(c).segment(lo, hi - lo + 1).maxCoeff();
    }
  return map;
}

// The body seen from above: the feet's midpoint and mean heading.
maps::Pose2 bodyOf(const planners::Stance& s) {
  const maps::Pose2 &l = s.left.pose, &r = s.right.pose;
  return {(l.x + r.x) / 2, (l.y + r.y) / 2, std::atan2(std::sin(l.yaw) + std::sin(r.yaw), std::cos(l.yaw) + std::cos(r.yaw))};
}

maps::Pose2 between(const maps::Pose2& a, const maps::Pose2& b, double s) {
  return {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), maps::wrapAngle(a.yaw + s * maps::wrapAngle(b.yaw - a.yaw))};
}

class Simulation {
 public:
  Simulation(const WalkScenario& s, const maps::GridMap& terrain, int index, const PerceptionFactory& perception, StepObserver observer)
      : s_(s), terrain_(terrain), observer_(std::move(observer)), planner_(optionsFor(s, 0)), first_planner_(optionsFor(s, s.budget.first)),
        think_planner_(optionsFor(s, s.budget.think)), rng_(s.experimenter.seed + 104729u * unsigned(index)) {
    run_.index = index;
    run_.start = s.starts[std::size_t(index) % s.starts.size()];
    obstacles_ = randomised(s, index);
    run_.obstacles = obstacles_;
    stance_ = estimate_ = planners::Stance::standing(run_.start, s.robot.stance_width);
    body_before_ = body_after_ = bodyOf(stance_);
    rebuildTruth();
    if (perception) perception_ = perception(obstacles_, world(0));
  }

  WalkRun run() {
    double t = 0;
    Plan previous;
    bool changed = false;  // the first plan is no replanning
    double observed = -1.0;  // the camera watches for a second before the first plan
    while (t < s_.duration) {
      stance_.time = t;
      const maps::TimedMap* planning_map = truth_.get();
      std::unique_ptr<maps::TimedMap> seen, bare;
      planners::PlanningProblem problem;
      problem.start = stance_;
      problem.goal = currentGoal();
      if (perception_) {
        perception_->observe(observed, t, [this](double at) { return world(at); });
        observed = t;
        std::vector<maps::Obstacle> now_seen = perception_->obstacles(s_.velocities_known);
        if (const maps::GridMap* floor = perception_->terrain()) {  // a map of the floor instead of tracks
          perceived_ = std::make_unique<maps::TimedMap>(*floor, std::vector<maps::Obstacle>{});
          grown_ = std::make_unique<maps::TimedMap>(dilatedOccupancy(*floor, s_.perception.plan_margin), std::vector<maps::Obstacle>{});
        } else if (!perceived_ || !agree(now_seen, perceived_->obstacles(), t)) {
          grown_ = std::make_unique<maps::TimedMap>(terrain_, planningObstacles(now_seen, s_.perception.plan_margin, terrain_));
          perceived_ = std::make_unique<maps::TimedMap>(terrain_, std::move(now_seen));
        }
        planning_map = grown_.get();
        problem.start = estimatedStance();
        if (const auto g = perception_->goal()) problem.goal.position = *g;
      } else if (!s_.velocities_known && !truth_->movingObstacles().empty()) {
        seen = std::make_unique<maps::TimedMap>(terrain_, believed(obstacles_, t, false));
        planning_map = seen.get();
      }
      problem.map = planning_map, problem.robot = &s_.robot;
      if (perception_) problem.check_map = perceived_.get();
      const planners::FootstepPlanner& planner = run_.steps.empty() ? first_planner_ : planner_;
      Plan plan = planner.replan(problem, previous);
      if (perception_ && plan.steps.empty() && plan.status != PlanStatus::Reached) {
        // The margin may close the only way out of where the robot stands: then plan in what is seen.
        problem.map = perceived_.get(), problem.check_map = nullptr;
        plan = planner.replan(problem, previous);
        if (plan.steps.empty() && plan.status != PlanStatus::Reached && !perception_->terrain()) {
          // Nor in it: then in the obstacles as seen, without the margin the sensor adds
          // for what it may have missed - a perceived blade is twice as wide as it is,
          // and inside its circle that can leave no safe step where there is one.
          bare = std::make_unique<maps::TimedMap>(terrain_, perception_->seenObstacles(s_.velocities_known));
          problem.map = bare.get();
          plan = planner.replan(problem, previous);
        }
      }
      WalkStep record;
      record.time = t, record.planning_ms = plan.planning_ms, record.expansions = plan.expansions, record.status = plan.status;
      record.first_solution_ms = plan.first_solution_ms;
      record.reason = plan.reason;
      record.plan_steps = int(plan.steps.size()), record.reused = plan.reused, record.reused_prefix = plan.reused_prefix;
      record.after_change = changed;
      changed = false;
      if (plan.steps.empty() && plan.status != PlanStatus::Reached) {
        // No safe sequence of steps: rather than stand where a mover will come, take
        // the step that stays clear of the movers longest.
        if (!problem.map->movingObstacles().empty())
          if (const auto escape = planner.escape(problem)) plan.steps = {*escape}, record.escaped = true;
      }
      if (!thought_ && plan.status == PlanStatus::Partial && mayStandAndThink(problem, plan)) {
        // A partial plan among movers, from where none can reach the feet, that keeps
        // to where none can: the step's budget found no window through them. Standing
        // there is safe, so the robot stands through the think budget and plans from
        // its end with it. A gauntlet run whose 2 s first plan fell short of the goal
        // dithered at a blade's circle for its 120 s on 0.5 s plans.
        problem.start.time = t + s_.budget.think;
        previous = think_planner_.replan(problem, {});
        record.thought = true, record.planning_ms = previous.planning_ms, record.expansions = previous.expansions;
        record.status = previous.status, record.reason = previous.reason, record.plan_steps = int(previous.steps.size());
        run_.last_plan = previous.steps;
        thought_ = true;
        t = stand(record, t, s_.budget.think);
        if (stopped()) break;
        continue;
      }
      thought_ = false;
      run_.last_plan = plan.steps;
      if (plan.steps.empty()) {
        if (plan.status == PlanStatus::Reached && reachGoal()) {  // standing in the goal already
          if (done_) break;
          previous = {}, changed = true;
          continue;
        }
        // No step to take: stand through one cycle.
        t = stand(record, t, s_.robot.step_duration);
        previous = {};
        if (stopped()) break;
        continue;
      }
      const planners::PlannedStep& step = plan.steps.front();
      execute(step, t, record);
      t += step.duration;
      previous = plan;
      previous.steps.erase(previous.steps.begin());
      finishStep(record);
      if (stopped()) break;
      if (currentGoal().reachedBy(record.foothold, stance_.swingFoot()) && reachGoal()) {
        if (done_) break;
        previous = {}, changed = true;
      } else if (s_.goal_moves && previous.steps.size() <= 2 && s_.goals.size() > 1) {
        nextGoal();  // about to reach it: the goal moves on
        ++run_.goal_moves;
        previous = {}, changed = true;
      }
      if (push(previous, t)) changed = true;
    }
    run_.end_time = std::min(t, s_.duration);
    const bool tour = s_.goals.size() > 1;
    if (run_.outcome.empty()) run_.outcome = done_ ? "reached" : tour ? "walked " + std::to_string(int(run_.end_time)) + " s" : "time out";
    run_.success = run_.collisions == 0 && (tour ? run_.end_time >= s_.duration : done_ && topTreadOk());
    if (done_ && !topTreadOk()) run_.outcome = "reached, but not on the top tread";
    if (perception_) run_.perception = perception_->accuracy();
    return std::move(run_);
  }

 private:
  const Eigen::Vector2d& goal() const { return s_.goals[goal_index_]; }
  planners::Goal currentGoal() const {
    planners::Goal g;
    g.position = goal(), g.tolerance = s_.goal_tolerance, g.both_feet = s_.goal_both_feet;
    return g;
  }
  void nextGoal() { goal_index_ = (goal_index_ + 1) % s_.goals.size(); }

  // The robot arrives: a single goal ends the run; a tour moves on to the next goal.
  bool reachGoal() {
    ++run_.goals_reached;
    run_.goals_visited.push_back(goal());
    if (s_.goals.size() == 1) {
      done_ = true;
      return true;
    }
    nextGoal();
    return true;
  }

  bool topTreadOk() const {
    if (!s_.top_tread) return true;
    return std::abs(stance_.left.z - *s_.top_tread) < 0.01 && std::abs(stance_.right.z - *s_.top_tread) < 0.01;
  }

  // The world as the camera sees it at time `at`: the body moves from the last stance
  // to the new one over the step.
  WorldView world(double at) const {
    const double span = step_end_ - step_start_;
    const double s = span > 0 ? std::clamp((at - step_start_) / span, 0.0, 1.0) : 1.0;
    return {at, &obstacles_, between(body_before_, body_after_, s), goal()};
  }

  // Where the planner believes the feet are: where the steps taken put them (the
  // robot's odometry), unless the perceived body places them elsewhere - by its true
  // offsets from the feet, the robot's kinematics - by more than the camera's own
  // error. Taking every sighting at face value moved the feet by millimetres and
  // their headings by a fraction of a degree each cycle, enough to snap the landings
  // of a plan made beside a marker into another heading bin, onto the marker.
  planners::Stance estimatedStance() {
    constexpr double kAgreeMetres = 0.01, kAgreeRadians = 0.0175;
    if (const auto seen = perception_->robot()) {
      const maps::Pose2 body = bodyOf(stance_);
      planners::Stance placed = estimate_;
      for (auto [estimated, truth] : {std::pair{&placed.left, &stance_.left}, std::pair{&placed.right, &stance_.right}})
        *estimated = *truth, estimated->pose = seen->compose(body.relative(truth->pose));
      const maps::Pose2 drift = bodyOf(estimate_).relative(bodyOf(placed));
      if (run_.stance_errors.empty() || drift.position().norm() > kAgreeMetres || std::abs(drift.yaw) > kAgreeRadians) estimate_ = placed;
    }
    estimate_.next_swing = stance_.next_swing, estimate_.time = stance_.time;
    run_.stance_errors.push_back((estimate_.stanceFoot().pose.position() - stance_.stanceFoot().pose.position()).norm());
    return estimate_;
  }

  void execute(const planners::PlannedStep& planned, double t, WalkStep& record) {
    planners::PlannedStep step = planned;
    if (perception_) {
      // The step is taken relative to the real stance foot, as it was planned from the believed one.
      const maps::Pose2 relative = estimate_.stanceFoot().pose.relative(planned.foothold.pose);
      step.foothold.pose = stance_.stanceFoot().pose.compose(relative);
      (estimate_.next_swing == robots::Foot::Left ? estimate_.left : estimate_.right) = planned.foothold;
    }
    body_before_ = bodyOf(stance_);
    const Foothold stance = stance_.stanceFoot(), from = stance_.swingFoot();
    const JudgedStep judged = judgeStep(s_.robot, terrain_, standing_, stance, from, step.foothold.pose);
    record.collision = judged.fault;
    if (record.collision.empty()) record.collision = moverHit(stance, from, step.foothold.pose, t, judged);
    // Safe, but refused by the true world's checker: it came within the checker's
    // 4 cm round a mover.
    const planners::StepChecker truth_check(s_.robot, *truth_);
    if (record.collision.empty() && !truth_check.step(stance, from, step.foothold.pose, t).ok) record.near_miss = true;
    const double z = judged.z;
    record.foothold = step.foothold;
    if (record.collision.empty()) record.foothold.z = z;
    const bool over_hull = truth_->terrainOccupied(truth_check.sweptRegion(from.pose, step.foothold.pose, 0)) > 0;
    record.steps_over = truth_->terrainOccupied(centreStrip(from, step.foothold)) > 0;
    record.cuts_corner = over_hull && !record.steps_over;
    (stance_.next_swing == robots::Foot::Left ? stance_.left : stance_.right) = record.foothold;
    stance_.next_swing = robots::other(stance_.next_swing);
    body_after_ = bodyOf(stance_);
    step_start_ = t, step_end_ = t + step.duration;
  }

  // Whether the robot may stand and plan for longer: among moving obstacles, none of
  // which can reach its feet (believed where the planner believes them) at the start
  // or anywhere along the plan. A plan that takes a window through the movers to a
  // haven beyond (partial plans end in havens) is followed instead: a gauntlet run
  // that thought after each step of such a plan threw it away each time, planning
  // from 2 s later, and stood at the first blade for 80 s.
  bool mayStandAndThink(const planners::PlanningProblem& problem, const planners::Plan& plan) const {
    if (problem.map->movingObstacles().empty() || !(s_.budget.think > s_.budget.step)) return false;
    return planners::StepChecker(s_.robot, *problem.map).keepsToHavens(problem.start, plan.steps);
  }

  // The robot stands from t for `duration`; whatever hits its feet in the true world
  // meanwhile is the record's collision. Returns the time it is done.
  double stand(WalkStep& record, double t, double duration) {
    record.waited = true;
    for (const Foothold* f : {&stance_.left, &stance_.right})
      if (record.collision.empty() && touched(maps::transformed(s_.robot.sole(), f->pose), t, t + duration, -1))
        record.collision = "a moving obstacle hit a standing foot";
    finishStep(record);
    return t + duration;
  }

  // Whether a moving obstacle taller than `above` overlaps `region` in the true world
  // during [t0, t1], sampled every millisecond (a 0.7 m blade at 45 deg/s: its tip
  // moves half a millimetre).
  bool touched(const maps::Polygon& region, double t0, double t1, double above) const {
    for (double t = t0; t <= t1 + 1e-9; t += 0.001)
      if (truth_->at(t).movingContact(region, above)) return true;
    return false;
  }

  // What a moving obstacle does to a step the static judge passed, sampled every
  // millisecond in the true world: meets the stance sole during the swing, the landing
  // sole through the next step's swing, or the swing (movers over the leg's clearance).
  std::string moverHit(const Foothold& stance, const Foothold& from, const maps::Pose2& landing, double t, const JudgedStep& judged) const {
    const double arrival = t + judged.duration, higher = std::max(judged.z, from.z);
    const maps::Polygon sole = s_.robot.sole();
    if (touched(maps::transformed(sole, stance.pose), t, arrival, -1)) return "a moving obstacle hit the stance foot";
    if (touched(maps::transformed(sole, landing), arrival, arrival + s_.robot.step_duration, -1)) return "landed in a moving obstacle's way";
    if (touched(judged.swept, t, arrival, higher + s_.robot.leg_clearance)) return "a moving obstacle hit the swing leg";
    return {};
  }

  void finishStep(const WalkStep& record) {
    if (!record.collision.empty()) ++run_.collisions;
    run_.near_misses += record.near_miss;
    run_.steps.push_back(record);
    if (observer_) observer_(record);
  }

  bool stopped() {
    if (s_.stop_on_collision && run_.collisions > 0) {
      run_.outcome = "collision: " + run_.steps.back().collision;
      return true;
    }
    return false;
  }

  // The experimenter pushes a standing obstacle onto a step a few ahead in the plan.
  // He blocks the path, never traps the robot: a push after which no sequence of
  // safe steps leads to the goal is taken back.
  bool push(const Plan& plan, double now) {
    const Experimenter& e = s_.experimenter;
    if (e.every <= 0 || run_.steps.size() % std::size_t(e.every) != 0 || int(plan.steps.size()) <= e.ahead_min) return false;
    std::vector<std::size_t> movable;
    for (std::size_t i = 0; i < obstacles_.size(); ++i)
      if (!obstacles_[i].moving() && obstacles_[i].kind == maps::ObstacleKind::Keepout && farFromFeet(obstacles_[i].pose.position()))
        movable.push_back(i);
    if (movable.empty()) return false;
    const int ahead = std::uniform_int_distribution<int>(e.ahead_min, std::min(e.ahead_max, int(plan.steps.size()) - 1))(rng_);
    const Eigen::Vector2d target = plan.steps[std::size_t(ahead)].foothold.pose.position();
    if (!farFromFeet(target) || (target - goal()).norm() < s_.goal_tolerance + 0.3) return false;
    maps::Obstacle& o = obstacles_[movable[std::uniform_int_distribution<std::size_t>(0, movable.size() - 1)(rng_)]];
    const maps::Pose2 before = o.pose;
    o.pose = {target.x(), target.y(), std::uniform_real_distribution<double>(-std::numbers::pi, std::numbers::pi)(rng_)};
    if (perception_)  // never where the camera cannot see it: behind the robot's body
      for (const maps::ObstaclePiece& piece : o.pieces)
        if (perception_->hides(maps::transformed(piece.outline, o.pose), world(now))) {
          o.pose = before;
          return false;
        }
    rebuildTruth();
    planners::PlanningProblem problem;
    problem.map = truth_.get(), problem.robot = &s_.robot, problem.start = stance_, problem.goal = currentGoal();
    problem.start.time = now;
    const PlanStatus after = planner_.plan(problem).status;
    if (after == PlanStatus::Unreachable || after == PlanStatus::Invalid) {
      o.pose = before;
      rebuildTruth();
      return false;
    }
    ++run_.pushes;
    return true;
  }

  bool farFromFeet(const Eigen::Vector2d& p) const {
    return (p - stance_.left.pose.position()).norm() > s_.experimenter.clearance &&
           (p - stance_.right.pose.position()).norm() > s_.experimenter.clearance;
  }

  void rebuildTruth() {
    truth_ = std::make_unique<maps::TimedMap>(terrain_, obstacles_);
    standing_.clear();
    std::copy_if(obstacles_.begin(), obstacles_.end(), std::back_inserter(standing_), [](const maps::Obstacle& o) { return !o.moving(); });
  }

  const WalkScenario& s_;
  const maps::GridMap& terrain_;
  StepObserver observer_;
  planners::FootstepPlanner planner_, first_planner_, think_planner_;
  std::mt19937 rng_;
  WalkRun run_;
  std::vector<maps::Obstacle> obstacles_;
  std::unique_ptr<maps::TimedMap> truth_;  // the true world
  std::vector<maps::Obstacle> standing_;   // its obstacles that stand still, for the step judge
  planners::Stance stance_, estimate_;  // the real feet and where the planner believes them
  std::unique_ptr<WalkPerception> perception_;
  // The map from perception, in which plans are kept while they stay safe, and the
  // same grown by the plan margin, in which they are made.
  std::unique_ptr<maps::TimedMap> perceived_, grown_;
  maps::Pose2 body_before_, body_after_;  // over the last step, for the camera
  double step_start_ = 0, step_end_ = 0;
  std::size_t goal_index_ = 0;
  bool done_ = false;
  bool thought_ = false;  // the last cycle stood and planned with the think budget
};

}  // namespace

maps::GridMap flatTerrain(const WalkScenario& s) {
  maps::GridMap m = maps::GridMap::covering(s.map_min, s.map_max, s.resolution);
  m.add(maps::kHeight, 0.0f);
  m.add(maps::kOccupancy, 0.0f);
  return m;
}

maps::GridMap scenarioTerrain(const WalkScenario& s, gpu::Context* context) {
  if (s.terrain.scene.empty()) return flatTerrain(s);
  if (!context) throw InputError(s.path, "terrain.scene", "needs a GPU context for its top-down render");
  const render::Scene scene = render::loadScene(s.terrain.scene);
  maps::SceneHeightOptions h;
  h.min = s.map_min, h.max = s.map_max, h.cell = s.resolution;
  h.ignore = {s.terrain.ignore.begin(), s.terrain.ignore.end()};
  h.keepout = {s.terrain.keepout.begin(), s.terrain.keepout.end()};
  return maps::renderHeightMap(*context, scene, h);
}

WalkRun simulateWalk(const WalkScenario& scenario, const maps::GridMap& terrain, int index, const PerceptionFactory& perception,
                     const StepObserver& observer) {
  return Simulation(scenario, terrain, index, perception, observer).run();
}

}  // namespace sensable::bench

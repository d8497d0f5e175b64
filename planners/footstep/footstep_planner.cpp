#include "planners/footstep/footstep_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <mutex>

#include "engine/core/error.h"
#include "engine/core/flat_hash_map.h"
#include "planners/footstep/step_checker.h"
#include "planners/footstep/swing.h"

namespace sensable::planners {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Node {
  Foothold foothold;
  int parent = -1;
  int action = -1;
  double g = kInf;
  double h = std::numeric_limits<double>::quiet_NaN();  // NaN until the search first needs it
  double landed = 0;  // time the foot is down and the next swing starts
  double duration = 0, apex = 0;
  bool steps_over = false;
  bool goal = false;  // the goal is reached with this foot down
  bool open = false, closed = false, inconsistent = false;
};

struct StateKey {
  std::uint64_t place;
  std::int64_t when;
  bool operator==(const StateKey&) const = default;
};
struct StateKeyHash {
  std::uint64_t operator()(const StateKey& k) const { return k.place ^ mixBits(std::uint64_t(k.when)); }
};

// A state's node and its cost so far (also in the node; here it spares a cache miss).
struct Indexed {
  int id = -1;
  double g = kInf;
};

struct Entry {
  double key, g;
  int id;
  bool operator>(const Entry& o) const { return key > o.key || (key == o.key && g < o.g); }  // ties: deeper first
};

}  // namespace

// The search's tables, kept between plans: a fresh search would fault in new pages
// for every table as it grows, a sixth of a plan's time on the stair approach.
struct SearchMemory {
  std::mutex in_use;  // one search at a time
  std::vector<Node> nodes;
  FlatHashMap<StateKey, Indexed, StateKeyHash> index{1 << 12};
  std::vector<Entry> open;
  StepChecker::GroundCache ground{1 << 12};
};

namespace {

bool finitePose(const maps::Pose2& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw); }

// Where the last foot may be when the goal is reached: with both feet, as far as half
// a step from the feet's midpoint (so that the heuristic stays admissible).
Goal lastFootGoal(const PlanningProblem& p) {
  Goal g = p.goal;
  if (g.both_feet) g.tolerance += p.robot->maxReach() / 2;
  return g;
}

// One search over the lattice; the pieces plan(), replan() and the anytime loop share.
// A step from the state being expanded that the checker passed, waiting to be costed.
struct SafeStep {
  std::size_t action;
  maps::Pose2 landing;
  StepVerdict verdict;
};

class Search {
 public:
  Search(const FootstepPlanner& planner, const PlanningProblem& problem, SearchMemory& memory)
      : planner_(planner),
        options_(planner.options()),
        anytime_(options_.anytime),
        timed_(!problem.map->movingObstacles().empty()),
        problem_(problem),
        robot_(*problem.robot),
        started_(Clock::now()),  // the heuristic's grid search counts as planning
        deadline_(options_.termination.usesClock()
                      ? started_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.termination.seconds))
                      : Clock::time_point::max()),
        checker_(*problem.robot, *problem.map, &memory.ground,
                 {options_.moving_time_margin, options_.moving_spread_rate, options_.moving_spread_max, problem.start.time, options_.ground_margin}),
        nodes_(memory.nodes),
        index_(memory.index),
        open_(memory.open) {
    nodes_.clear(), index_.clear(), open_.clear();
  }

  // Two roots: the swing foot where it stands (never expanded) and the stance foot.
  int addRoots() {
    Node from;
    from.foothold = problem_.start.swingFoot();
    nodes_.push_back(from);
    Node stance;
    stance.foothold = problem_.start.stanceFoot();
    stance.parent = 0;
    stance.g = 0;
    stance.landed = problem_.start.time;
    nodes_.push_back(stance);
    index_.tryEmplace(key(stance.foothold, stance.landed), {1, 0.0});
    if (problem_.goal.reachedBy(stance.foothold, from.foothold)) best_goal_ = 1, nodes_[1].goal = true;
    return 1;
  }

  // Appends a checked step as a child of `parent`, or improves the state's node, and
  // queues it unless `queue` is false (the caller pushes it later).
  int relax(int parent, int action, const maps::Pose2& landing, const StepVerdict& v, double cost, bool queue = true) {
    const Foothold foothold{other(nodes_[std::size_t(parent)].foothold.foot), landing, v.z};
    const double g = nodes_[std::size_t(parent)].g + cost;
    const StateKey k = key(foothold, nodes_[std::size_t(parent)].landed + v.duration);
    const auto [slot, fresh] = index_.tryEmplace(k, {int(nodes_.size()), kInf});
    if (g >= slot->g) return -1;
    slot->g = g;
    const int id = slot->id;
    if (fresh) {
      Node n;
      n.foothold = foothold;
      nodes_.push_back(n);
    }
    Node& n = nodes_[std::size_t(id)];
    n.g = g, n.parent = parent, n.action = action, n.foothold = foothold;
    n.landed = nodes_[std::size_t(parent)].landed + v.duration;
    n.duration = v.duration, n.apex = v.apex, n.steps_over = v.steps_over;
    n.goal = problem_.goal.reachedBy(foothold, nodes_[std::size_t(parent)].foothold);
    if (n.goal && (best_goal_ < 0 || g < nodes_[std::size_t(best_goal_)].g)) best_goal_ = id;
    if (n.closed && anytime_) {
      n.inconsistent = true;  // ARA*: kept for the next, lower weight
    } else {
      n.closed = false;  // A*: the heuristic need not be consistent, so reopen
      if (queue) push(id);
    }
    return id;
  }

  // Queues a state, unless the heuristic says the goal cannot be reached from it.
  void push(int id) {
    Node& n = nodes_[std::size_t(id)];
    if (std::isnan(n.h)) n.h = estimate(n);
    if (!std::isfinite(n.h)) return;
    n.open = true;
    open_.push_back({n.g + weight_ * n.h, n.g, id});
    std::push_heap(open_.begin(), open_.end(), std::greater<>());
  }

  // The heuristic, and short of the goal one step at least, two if no single step
  // from here could reach it with the terrain ignored (checked exactly near the goal,
  // where the distance-based estimate is near zero: it takes the lattice's wide goal
  // plateau away).
  double estimate(const Node& n) {
    if (n.goal) return 0;
    const StepProgress& progress = heuristic().progress();
    double far = std::max(heuristic()(n.foothold), midpointEstimate(n));
    if (options_.torso_guide.enabled) far = std::max(far, guide()(torsoOf(n)));
    if (far >= 2 * progress.cheapest) return far;
    return std::max(far, finishesNext(n.foothold) ? progress.cheapest : 2 * progress.cheapest);
  }

  // The midpoint bound (heuristic.h) from the straight-line distance: exact about
  // both-feet goals, where the last foot's distance loses half a step.
  double midpointEstimate(const Node& n) {
    const StepProgress& progress = heuristic().progress();
    const Foothold& partner = nodes_[std::size_t(n.parent)].foothold;
    const Eigen::Vector2d midpoint = (n.foothold.pose.position() + partner.pose.position()) / 2;
    const Goal& goal = problem_.goal;
    // A one-foot goal: the midpoint ends up to half a step from the last foot.
    const double slack = goal.both_feet ? 0.0 : progress.reach / 2;
    const double metres = (midpoint - goal.position).norm() - goal.tolerance - slack;
    return progress.midpointCost(metres, n.action);
  }

  bool finishesNext(const Foothold& stance) const {
    const Foot swing = other(stance.foot);
    for (const auto& action : robot_.actions)
      if (problem_.goal.reachedBy({swing, planner_.snap(stance.pose.compose(action.forSwing(swing))), 0}, stance)) return true;
    return false;
  }

  // Built on first use: a kept plan (plan reuse) needs no grid search.
  // Cost terms with torso bounds (occlusion) join it there; visibility depends on the
  // heading, which the grid has not, and gives none.
  const Heuristic& heuristic() {
    if (!heuristic_) {
      heuristic_.emplace(*problem_.map, lastFootGoal(problem_), planner_.progress(robot_),
                         TerrainLimits{robot_.leg_clearance, robot_.max_step_up, robot_.max_step_down}, options_.heuristic);
      if (options_.heuristic.kind == HeuristicKind::Dijkstra) {
        const StepProgress& p = heuristic_->progress();
        for (const auto& term : problem_.costs)
          if (auto bounds = term->torsoCostBounds(heuristic_->grid(), problem_.map->terrain()))
            heuristic_->addTermBounds({std::move(*bounds), p.stride_max + p.stride_slack});
      }
    }
    return *heuristic_;
  }

  const TorsoGuide& guide() {
    if (!guide_) {
      guide_.emplace(heuristic(), lastFootGoal(problem_), heuristic().progress(), planner_.torsoMotion(robot_),
                     TerrainLimits{robot_.leg_clearance, robot_.max_step_up, robot_.max_step_down}, problem_.costs, problem_.map->terrain(),
                     options_.torso_guide);
    }
    return *guide_;
  }

  // The torso after the step to `n`.
  maps::Pose2 torsoOf(const Node& n) const { return torsoBetween(n.foothold, nodes_[std::size_t(n.parent)].foothold); }

  // Expands until the best goal's cost is below every open key, the budget ends or
  // the open list empties. Returns false when the budget ended.
  bool improve() {
    while (!open_.empty()) {
      const Entry top = open_.front();
      Node& n = nodes_[std::size_t(top.id)];
      if (!n.open || top.g != n.g) {  // stale entry
        popOpen();
        continue;
      }
      if (best_goal_ >= 0 && nodes_[std::size_t(best_goal_)].g <= top.key) return true;
      if (expansions_ >= options_.termination.expansions) return false;
      if ((expansions_ & 15) == 15 && Clock::now() > deadline_) return false;  // the clock every 16th
      ++expansions_;
      popOpen();
      n.open = false, n.closed = true;
      if (expand(top.id)) notePartial(top.id);
    }
    return true;
  }

  // The partial plan's end: the expanded state nearest the goal among those with a
  // safe next step and where the robot may stand and wait (havens: no moving obstacle
  // can reach either foot), so that a partial plan does not lead into a dead end or
  // a trap; the nearest with a next step if no haven was seen.
  void notePartial(int id) {
    const Node& n = nodes_[std::size_t(id)];
    auto better = [&](int other) {
      if (other < 0) return true;
      const Node& o = nodes_[std::size_t(other)];
      return n.h < o.h || (n.h == o.h && n.g < o.g);
    };
    if (better(nearest_)) nearest_ = id;
    const Foothold& partner = nodes_[std::size_t(n.parent)].foothold;
    if (better(nearest_haven_) && checker_.haven(n.foothold.pose, partner.pose, n.landed)) nearest_haven_ = id;
  }

  void popOpen() {
    std::pop_heap(open_.begin(), open_.end(), std::greater<>());
    open_.pop_back();
  }

  // The open state with the lowest key, or the start if none.
  int frontier() const {
    const Entry* best = nullptr;
    for (const Entry& e : open_) {
      const Node& n = nodes_[std::size_t(e.id)];
      if (n.open && e.g == n.g && (!best || *best > e)) best = &e;
    }
    return best ? best->id : 1;
  }

  // Relaxes every safe step from `id`; false if there was none (a dead end).
  bool expand(int id) {
    const Node n = nodes_[std::size_t(id)];  // copies: relax() may grow the vector
    const Foothold from = nodes_[std::size_t(n.parent)].foothold;
    const Foot swing = other(n.foothold.foot);
    bool any = false;
    std::vector<std::pair<std::size_t, maps::Pose2>> skipped;
    std::vector<SafeStep>& safe = safe_steps_;
    safe.clear();
    const maps::Pose2& at = n.foothold.pose;
    const double c = std::cos(at.yaw), s = std::sin(at.yaw);  // once for every action
    for (std::size_t a = 0; a < robot_.actions.size(); ++a) {
      const maps::Pose2 step = robot_.actions[a].forSwing(swing);
      const maps::Pose2 landing = planner_.snap({at.x + c * step.x - s * step.y, at.y + s * step.x + c * step.y, at.yaw + step.yaw});
      // Without moving obstacles a state is its foothold alone, and cost terms add
      // nothing negative: a state already reached as cheaply needs no step check.
      if (!timed_ && reachedAsCheaply({swing, landing, 0}, n.g + planner_.actionCost(robot_, robot_.actions[a]))) {
        skipped.emplace_back(a, landing);
        continue;
      }
      const StepVerdict v = checker_.step(n.foothold, from, landing, n.landed, {checksStance(id)});
      if (!v.ok) {
        if (id == 1) ++root_refusals_[v.reason];
        continue;
      }
      safe.push_back({a, landing, v});
      any = true;
    }
    // The cost terms see the expansion's steps together first, so that a term that
    // answers in batches (occlusion on the GPU) makes one query for all of them.
    if (!problem_.costs.empty() && !safe.empty()) {
      std::vector<StepPair>& pairs = step_pairs_;
      pairs.clear();
      for (const SafeStep& step : safe) pairs.push_back({n.foothold, {swing, step.landing, step.verdict.z}});
      for (const auto& term : problem_.costs) term->prepare(pairs);
    }
    for (const SafeStep& step : safe)
      relax(id, int(step.action), step.landing, step.verdict,
            stepCost(n.foothold, step.action, {swing, step.landing, step.verdict.z}, n.landed + step.verdict.duration));
    // A dead end only if no skipped step is safe either.
    for (std::size_t i = 0; !any && i < skipped.size(); ++i) any = checker_.step(n.foothold, from, skipped[i].second, n.landed, {checksStance(id)}).ok;
    return any;
  }

  // Whether steps from the state check its stance foot against moving obstacles: not
  // from a trusted start (PlannerOptions::trust_start). Its stance foot stays down
  // whatever the robot does next, so refusing every step for it only left the robot
  // standing, until the obstacle hit the other foot. A mover that a perceived start
  // meets is mostly one whose trailing edge has just passed by.
  bool checksStance(int id) const { return id != 1 || !options_.trust_start; }

  bool reachedAsCheaply(const Foothold& f, double g) const {
    const Indexed* state = index_.find(key(f, 0));
    return state && state->g <= g;
  }

  double stepCost(const Foothold& stance, std::size_t action, const Foothold& landing, double arrival) const {
    double cost = planner_.actionCost(robot_, robot_.actions[action]);
    if (!problem_.costs.empty()) {
      const maps::MapAtTime at = problem_.map->at(arrival);
      for (const auto& term : problem_.costs) cost += term->cost(stance, landing, at);
    }
    return cost;
  }

  // ARA*'s step to a lower weight: everything open or inconsistent is queued again
  // with the new keys, and nothing is closed.
  void lowerWeight(double weight) {
    weight_ = weight;
    open_.clear();
    for (std::size_t i = 1; i < nodes_.size(); ++i) {
      Node& n = nodes_[i];
      const bool queue = n.open || n.inconsistent;
      n.closed = n.inconsistent = n.open = false;
      if (queue && std::isfinite(n.g)) push(int(i));
    }
  }

  // Goal cost over the lowest g + h still open or inconsistent (a lower bound on the
  // optimum for an admissible heuristic), and at most the weight once a round finished.
  double bound(bool finished) const {
    if (best_goal_ < 0) return kInf;
    double lowest = nodes_[std::size_t(best_goal_)].g;
    for (std::size_t i = 1; i < nodes_.size(); ++i) {
      const Node& n = nodes_[i];
      if ((n.open || n.inconsistent) && std::isfinite(n.g)) lowest = std::min(lowest, n.g + n.h);
    }
    const double g = nodes_[std::size_t(best_goal_)].g;
    const double ratio = lowest > 0 ? std::max(1.0, g / lowest) : 1.0;
    return finished ? std::min(weight_, ratio) : ratio;
  }

  Plan result(PlanStatus status, std::string reason) const {
    Plan plan;
    plan.status = status;
    plan.reason = std::move(reason);
    int last = status == PlanStatus::Reached ? best_goal_ : nearest_haven_ >= 0 ? nearest_haven_ : nearest_;
    // No expanded state beats the start: the robot stands in a pocket of the heuristic
    // (say, a gap the coarse grid sees but feet cannot pass). Follow the search's own
    // frontier then, the state it would have expanded next, so that replanning every
    // step walks out of the pocket instead of standing in it. Not where the start is
    // the best haven among moving obstacles: the frontier may lie in a blade's path,
    // and waiting where no obstacle comes is safe.
    const bool wait_in_haven = timed_ && nearest_haven_ == 1;
    if (status == PlanStatus::Partial && last == 1 && !wait_in_haven) last = frontier();
    plan.expansions = expansions_;
    plan.planning_ms = elapsedMs();
    if (last < 0) return plan;
    plan.cost = nodes_[std::size_t(last)].g;
    std::vector<int> chain;
    for (int id = last; id > 1; id = nodes_[std::size_t(id)].parent) chain.push_back(id);
    std::reverse(chain.begin(), chain.end());
    for (int id : chain) {
      const Node& n = nodes_[std::size_t(id)];
      const Node& stance = nodes_[std::size_t(n.parent)];
      const Foothold& from = nodes_[std::size_t(stance.parent)].foothold;
      PlannedStep s;
      s.foothold = n.foothold;
      s.action = n.action;
      s.start_time = stance.landed;
      s.duration = n.duration;
      s.steps_over = n.steps_over;
      s.swing_knots = swingKnots({from.pose.x, from.pose.y, from.z}, {n.foothold.pose.x, n.foothold.pose.y, n.foothold.z}, n.apex);
      plan.steps.push_back(std::move(s));
    }
    return plan;
  }

  // The lattice cell of a foothold and, on maps with moving obstacles, of its arrival
  // time: there the same foothold reached later is another state, so the search can
  // wait for a gap (step in place) instead of closing the foothold for good.
  StateKey key(const Foothold& f, double arrival) const {
    const auto ix = std::int64_t(std::lround(f.pose.x / options_.lattice)) & 0xFFFFFF;
    const auto iy = std::int64_t(std::lround(f.pose.y / options_.lattice)) & 0xFFFFFF;
    const auto bin = std::int64_t(std::lround(f.pose.yaw / (2 * std::numbers::pi / options_.yaw_bins)));
    const auto iyaw = ((bin % options_.yaw_bins) + options_.yaw_bins) % options_.yaw_bins;
    const std::uint64_t place = std::uint64_t(ix) | std::uint64_t(iy) << 24 | std::uint64_t(iyaw) << 48 | std::uint64_t(f.foot == Foot::Right) << 63;
    const std::int64_t when = timed_ ? std::int64_t(std::floor(arrival / options_.time_resolution)) : 0;
    return {place, when};
  }

  const StepChecker& checker() const { return checker_; }
  std::vector<Node>& nodes() { return nodes_; }
  int bestGoal() const { return best_goal_; }
  void setWeight(double w) { weight_ = w; }
  double weight() const { return weight_; }
  // "every step from the start is refused: 12 on an obstacle, 4 off the map", or empty
  // if some step from the start was safe.
  std::string rootRefusals() const {
    int total = 0;
    std::string parts;
    for (const auto& [why, count] : root_refusals_) {
      parts += (parts.empty() ? "" : ", ") + std::to_string(count) + " " + why;
      total += count;
    }
    return total == int(robot_.actions.size()) ? "every step from the start is refused: " + parts : "";
  }
  double elapsedMs() const { return std::chrono::duration<double, std::milli>(Clock::now() - started_).count(); }
  bool timeLeft() const { return expansions_ < options_.termination.expansions && Clock::now() < deadline_; }

 private:
  const FootstepPlanner& planner_;
  const PlannerOptions& options_;
  bool anytime_;
  bool timed_;
  const PlanningProblem& problem_;
  const robots::RobotModel& robot_;
  Clock::time_point started_, deadline_;
  StepChecker checker_;
  std::optional<Heuristic> heuristic_;
  std::optional<TorsoGuide> guide_;
  std::vector<Node>& nodes_;
  FlatHashMap<StateKey, Indexed, StateKeyHash>& index_;
  std::vector<Entry>& open_;  // a min-heap on the key
  double weight_ = 1;
  long expansions_ = 0;
  int best_goal_ = -1, nearest_ = -1, nearest_haven_ = -1;
  std::map<std::string, int> root_refusals_;  // why steps from the start were refused
  std::vector<SafeStep> safe_steps_;  // expand()'s, kept to spare an allocation per expansion
  std::vector<StepPair> step_pairs_;
};

// Why a problem cannot be planned, or empty if it can.
std::string refusal(const PlanningProblem& p, const StepChecker& checker, bool trust_start) {
  const Goal& goal = p.goal;
  if (!goal.position.allFinite() || !(goal.tolerance > 0) || !std::isfinite(goal.tolerance))
    return "no plan: the goal's position and tolerance must be finite (tolerance positive)";
  if (!p.map->terrain().geometry().contains(goal.position)) return "no plan: the goal lies off the map";
  for (const Foothold* f : {&p.start.left, &p.start.right}) {
    if (!finitePose(f->pose)) return std::string("no plan: the start's ") + robots::name(f->foot) + " foot pose is not finite";
    if (trust_start) continue;
    // The stance foot stays down through the first swing; the swing foot lifts now.
    const double hold = f->foot == p.start.next_swing ? 0.0 : p.robot->step_duration;
    const StepVerdict v = checker.foothold(f->pose, p.start.time, hold);
    if (!v.ok) return std::string("no plan: the start's ") + robots::name(f->foot) + " foot is " + v.reason;
  }
  const auto occupied = p.map->terrain().at(maps::kOccupancy, goal.position);
  if (occupied && *occupied > 0.5f) return "no plan: the goal lies in an obstacle";
  return {};
}

std::string unreachable(const std::string& root_refusals) {
  return root_refusals.empty() ? "no plan: no sequence of safe steps reaches the goal" : "no plan: " + root_refusals;
}

Plan refused(std::string why) {
  Plan plan;
  plan.status = PlanStatus::Invalid;
  plan.reason = std::move(why);
  return plan;
}

}  // namespace

const char* name(PlanStatus s) {
  switch (s) {
    case PlanStatus::Reached: return "reached";
    case PlanStatus::Partial: return "partial";
    case PlanStatus::Unreachable: return "unreachable";
    case PlanStatus::Invalid: return "invalid";
  }
  return "?";
}

bool Goal::reachedBy(const Foothold& last, const Foothold& other) const {
  const Eigen::Vector2d where = both_feet ? Eigen::Vector2d((last.pose.position() + other.pose.position()) / 2) : last.pose.position();
  if ((where - position).norm() > tolerance) return false;
  return !yaw || std::abs(maps::wrapAngle(last.pose.yaw - *yaw)) <= yaw_tolerance;
}

Stance Stance::standing(const maps::Pose2& centre, double stance_width, Foot next_swing) {
  Stance s;
  s.left = {Foot::Left, centre.compose({0, stance_width / 2, 0}), 0};
  s.right = {Foot::Right, centre.compose({0, -stance_width / 2, 0}), 0};
  s.next_swing = next_swing;
  return s;
}

FootstepPlanner::FootstepPlanner(PlannerOptions options) : options_(std::move(options)), memory_(std::make_shared<SearchMemory>()) {
  const PlannerOptions& o = options_;
  o.termination.validate("footstep planner");
  if (!(o.lattice > 0) || o.lattice > 0.1) throw InputError("footstep planner", "lattice", "must be in (0, 0.1] m");
  if (o.yaw_bins < 4 || o.yaw_bins > 720) throw InputError("footstep planner", "yaw_bins", "must be in [4, 720]");
  if (!(o.time_resolution > 0) || !std::isfinite(o.time_resolution))
    throw InputError("footstep planner", "time_resolution", "must be positive");
  if (!(o.step_cost > 0)) throw InputError("footstep planner", "step_cost", "must be positive");
  if (!(o.reuse_horizon > 0)) throw InputError("footstep planner", "reuse_horizon", "must be positive");
  if (!(o.moving_time_margin >= 0) || !std::isfinite(o.moving_time_margin))
    throw InputError("footstep planner", "moving_time_margin", "must be finite and not negative");
  if (!(o.moving_spread_rate >= 0) || !std::isfinite(o.moving_spread_rate) || !(o.moving_spread_max >= 0) || !std::isfinite(o.moving_spread_max))
    throw InputError("footstep planner", "moving_spread", "rate and most must be finite and not negative");
  if (!(o.ground_margin >= 0) || o.ground_margin > 0.1) throw InputError("footstep planner", "ground_margin", "must be in [0, 0.1] m");
  if (!(o.distance_weight >= 0) || !(o.turn_weight >= 0)) throw InputError("footstep planner", "weights", "must not be negative");
  if (!(o.weight >= 1) || !(o.anytime_weight >= 1) || !(o.anytime_step > 0))
    throw InputError("footstep planner", "weight", "heuristic weights must be at least 1, the anytime step positive");
}

maps::Pose2 FootstepPlanner::snap(const maps::Pose2& p) const {
  // Each heading bin maps to one double, so that lattice footholds repeat bit for bit.
  const double bin = 2 * std::numbers::pi / options_.yaw_bins;
  long k = std::lround(p.yaw / bin) % options_.yaw_bins;
  if (k < 0) k += options_.yaw_bins;
  const double yaw = 2 * k > options_.yaw_bins ? (k - options_.yaw_bins) * bin : k * bin;
  return {std::round(p.x / options_.lattice) * options_.lattice, std::round(p.y / options_.lattice) * options_.lattice, yaw};
}

StepProgress FootstepPlanner::progress(const robots::RobotModel& robot) const {
  const double snap_slack = options_.lattice * std::numbers::sqrt2 / 2;  // snapping moves a foothold this far at most
  StepProgress p;
  p.reach = robot.maxReach() + snap_slack;
  p.cheapest = kInf;
  p.pair_rate = kInf;
  p.pair_reach = p.reach;
  p.oblique.fill(kInf);
  const double bin = 2 * std::numbers::pi / StepProgress::kAngleBins;
  for (const auto& first : robot.actions) {
    const double c1 = actionCost(robot, first);
    p.cheapest = std::min(p.cheapest, c1);
    for (const auto& second : robot.actions) {
      const maps::Pose2 two = first.forSwing(Foot::Left).compose(second.forSwing(Foot::Right));
      const double pair = c1 + actionCost(robot, second);
      p.pair_rate = std::min(p.pair_rate, pair / (two.position().norm() + 2 * snap_slack));
      p.pair_reach = std::max(p.pair_reach, two.position().norm() + 2 * snap_slack);
      // Walking at an angle to the sole: the pair's progress along that angle, at the
      // least favourable angle of its bin; mirrored, as the right foot may lead.
      for (int i = 0; i < StepProgress::kAngleBins; ++i)
        for (double edge : {-0.5, 0.5})
          for (double side : {1.0, -1.0}) {
            const double angle = side * (i + edge) * bin;
            const double along = two.x * std::cos(angle) + two.y * std::sin(angle) + 2 * snap_slack;
            if (along > 0) p.oblique[std::size_t(i)] = std::min(p.oblique[std::size_t(i)], pair / along);
          }
    }
  }
  // Turning: what a turning step costs beyond the forward progress it makes, per
  // radian (snapping may add half a heading bin).
  p.yaw_slack = std::numbers::pi / options_.yaw_bins;
  p.turn_rate = kInf;
  for (const auto& a : robot.actions)
    if (a.yaw != 0)
      p.turn_rate = std::min(p.turn_rate, std::max(0.0, actionCost(robot, a) - p.pair_rate * std::max(0.0, a.x)) /
                                              (std::abs(a.yaw) + p.yaw_slack));
  if (!std::isfinite(p.turn_rate)) p.turn_rate = 0;  // no turning step: the lattice cannot turn, nothing to charge
  // The midpoint bound (heuristic.h): distance_weight and turn_weight both pay for
  // midpoint travel, the latter at 2 / stance_width per radian.
  const double w = robot.stance_width;
  p.step_cost = options_.step_cost;
  p.stride_rate = std::min(options_.distance_weight, 2 * options_.turn_weight / w);
  p.stride_slack = snap_slack * 2 + w * p.yaw_slack;
  p.stride_max = 0;
  for (const auto& a : robot.actions) {
    p.stride_max = std::max(p.stride_max, stride(robot, a) + w / 2 * std::abs(a.yaw));
    p.head_starts.push_back((stride(robot, a) + w * std::abs(a.yaw) + p.stride_slack) / 2);
  }
  for (double& rate : p.oblique) rate = std::max(rate, p.pair_rate);
  return p;
}

TorsoMotion FootstepPlanner::torsoMotion(const robots::RobotModel& robot) const {
  // Over a pair of steps (left, then right) the torso moves as the right foot does.
  TorsoMotion m;
  m.turn_rate = options_.turn_weight;
  m.max_turn = 0;
  m.advance.fill(0);
  const double bin = 2 * std::numbers::pi / TorsoMotion::kAngleBins;
  for (const auto& first : robot.actions)
    for (const auto& second : robot.actions) {
      const maps::Pose2 two = first.forSwing(Foot::Left).compose(second.forSwing(Foot::Right));
      m.max_turn = std::max(m.max_turn, std::abs(maps::wrapAngle(two.yaw)) / 2);
      for (int i = 0; i < TorsoMotion::kAngleBins; ++i)
        for (double side : {1.0, -1.0}) {  // the right foot may lead
          const double angle = i * bin;
          const double along = (two.x * std::cos(angle) + side * two.y * std::sin(angle)) / 2;
          m.advance[std::size_t(i)] = std::max(m.advance[std::size_t(i)], along);
        }
    }
  if (!(m.max_turn > 0)) m.max_turn = 1e-3;  // a robot that cannot turn: turning is never cheap
  for (double& a : m.advance) a = std::max(a, options_.lattice);
  return m;
}

double FootstepPlanner::stride(const robots::RobotModel& robot, const robots::StepAction& a) {
  return std::hypot(a.x, a.y - robot.stance_width);
}

double FootstepPlanner::actionCost(const robots::RobotModel& robot, const robots::StepAction& a) const {
  return options_.step_cost + options_.distance_weight * stride(robot, a) + options_.turn_weight * std::abs(a.yaw);
}

Plan FootstepPlanner::plan(const PlanningProblem& problem) const { return replan(problem, Plan{}); }

Plan FootstepPlanner::replan(const PlanningProblem& problem, const Plan& previous) const {
  if (!problem.map || !problem.robot) return refused("no plan: the problem has no map or no robot");
  problem.robot->validate("robot '" + problem.robot->name + "'");
  const std::lock_guard lock(memory_->in_use);
  Search search(*this, problem, *memory_);
  if (std::string why = refusal(problem, search.checker(), options_.trust_start); !why.empty()) return refused(std::move(why));
  const int root = search.addRoots();
  search.setWeight(options_.anytime ? options_.anytime_weight : options_.weight);

  // Plan reuse (§4.4): follow the previous steps while they stay valid (in the
  // problem's check_map, if it has one).
  std::optional<StepChecker> check_map_checker;
  if (problem.check_map && problem.check_map != problem.map) check_map_checker.emplace(*problem.robot, *problem.check_map, nullptr, CheckMargins{.ground = options_.ground_margin});
  const StepChecker& reuse_checker = check_map_checker ? *check_map_checker : search.checker();
  int tip = root, kept = 0;
  std::vector<int> prefix{root};  // queued only if the plan is not kept as it is
  for (const PlannedStep& step : previous.steps) {
    const Node stance = search.nodes()[std::size_t(tip)];
    const Foothold from = search.nodes()[std::size_t(stance.parent)].foothold;
    if (step.foothold.foot == stance.foothold.foot || step.action < 0 || std::size_t(step.action) >= problem.robot->actions.size()) break;
    StepVerdict v;
    if (stance.landed - problem.start.time > options_.reuse_horizon) {  // beyond the horizon: as planned
      v.ok = true, v.z = step.foothold.z, v.duration = step.duration, v.steps_over = step.steps_over;
      v.apex = step.swing_knots.size() > 1 ? step.swing_knots[1].z() : step.foothold.z;
    } else {
      v = reuse_checker.step(stance.foothold, from, step.foothold.pose, stance.landed, {search.checksStance(tip)});
    }
    if (!v.ok) break;
    const double cost = search.stepCost(stance.foothold, std::size_t(step.action), {step.foothold.foot, step.foothold.pose, v.z},
                                        stance.landed + v.duration);
    const int next = search.relax(tip, step.action, step.foothold.pose, v, cost, false);
    if (next < 0) break;  // the prefix revisits a state: search from here instead
    tip = next, ++kept;
    prefix.push_back(next);
  }
  if (kept > 0 && kept == int(previous.steps.size()) && search.bestGoal() == tip) {
    Plan plan = search.result(PlanStatus::Reached, "");
    plan.reused = true, plan.reused_prefix = kept, plan.first_solution_ms = plan.planning_ms;
    plan.suboptimality_bound = previous.suboptimality_bound;
    return plan;
  }
  for (int id : prefix) search.push(id);  // the search may leave the prefix anywhere, even at the first step

  bool finished = search.improve();
  const double first_solution_ms = search.bestGoal() >= 0 ? search.elapsedMs() : -1;
  double bound = search.bound(finished), finished_weight = search.weight();
  if (options_.anytime) {
    double weight = search.weight();
    while (finished && search.bestGoal() >= 0 && weight > 1 && search.timeLeft()) {
      weight = std::max(1.0, weight - options_.anytime_step);
      search.lowerWeight(weight);
      if (!search.improve()) break;  // the budget ended inside this round: keep the last finished bound
      bound = search.bound(true), finished_weight = weight;
    }
  }
  Plan plan = search.bestGoal() >= 0 ? search.result(PlanStatus::Reached, "")
              : !finished            ? search.result(PlanStatus::Partial, "the budget (" + options_.termination.describe() + ") ended before the goal was reached")
                                     : search.result(PlanStatus::Unreachable, unreachable(search.rootRefusals()));
  plan.weight = finished_weight;
  plan.suboptimality_bound = std::isfinite(bound) ? bound : 1.0;
  plan.reused_prefix = kept;
  plan.first_solution_ms = first_solution_ms;
  return plan;
}

namespace {

PlannedStep plannedStep(const Foothold& from, Foot swing, const maps::Pose2& landing, std::size_t action, double start, const StepVerdict& v) {
  PlannedStep s;
  s.foothold = {swing, landing, v.z};
  s.action = int(action);
  s.start_time = start;
  s.duration = v.duration;
  s.steps_over = v.steps_over;
  s.swing_knots = swingKnots({from.pose.x, from.pose.y, from.z}, {landing.x, landing.y, v.z}, v.apex);
  return s;
}

void requireMapAndRobot(const PlanningProblem& problem, const char* source) {
  if (!problem.map || !problem.robot) throw InputError(source, "problem", "has no map or no robot");
  problem.robot->validate("robot '" + problem.robot->name + "'");
}

}  // namespace

std::optional<PlannedStep> FootstepPlanner::joystick(const PlanningProblem& problem, const maps::Pose2& command) const {
  requireMapAndRobot(problem, "joystick");
  const robots::RobotModel& robot = *problem.robot;
  const StepChecker checker(robot, *problem.map);
  const Foothold& stance = problem.start.stanceFoot();
  const Foothold& from = problem.start.swingFoot();
  const Foot swing = problem.start.next_swing;
  const double side = swing == Foot::Left ? 1 : -1;
  std::optional<PlannedStep> best;
  double best_miss = kInf;
  for (std::size_t a = 0; a < robot.actions.size(); ++a) {
    const robots::StepAction& act = robot.actions[a];
    // The action as a displacement from feet-together, in the stance frame.
    const double miss = std::hypot(act.x - command.x, side * (act.y - robot.stance_width) - command.y) +
                        0.3 * std::abs(side * act.yaw - command.yaw);
    if (miss >= best_miss) continue;
    const maps::Pose2 landing = snap(stance.pose.compose(act.forSwing(swing)));
    const StepVerdict v = checker.step(stance, from, landing, problem.start.time);
    if (!v.ok) continue;
    best_miss = miss;
    best = plannedStep(from, swing, landing, a, problem.start.time, v);
  }
  return best;
}

std::optional<PlannedStep> FootstepPlanner::escape(const PlanningProblem& problem, double horizon) const {
  requireMapAndRobot(problem, "escape");
  if (!(horizon > 0) || !std::isfinite(horizon)) throw InputError("escape", "horizon", "must be positive and finite");
  const StepChecker checker(*problem.robot, *problem.map);
  const Foothold& stance = problem.start.stanceFoot();
  const Foothold& from = problem.start.swingFoot();
  const Foot swing = problem.start.next_swing;
  const double start = problem.start.time;
  std::optional<PlannedStep> best;
  double longest = 0;
  for (std::size_t a = 0; a < problem.robot->actions.size(); ++a) {
    const maps::Pose2 landing = snap(stance.pose.compose(problem.robot->actions[a].forSwing(swing)));
    // The ground as a plan needs it; of moving obstacles only the landing at its instant.
    const StepVerdict v = checker.step(stance, from, landing, start, {false, 0.0});
    if (!v.ok) continue;
    const double clear = checker.clearance(landing, start + v.duration, horizon);
    if (clear <= longest) continue;
    longest = clear;
    best = plannedStep(from, swing, landing, a, start, v);
  }
  return best;
}

}  // namespace sensable::planners

#pragma once
// Cost-to-go estimates in step-cost units, from a distance to the goal region by
// StepProgress. Euclidean: the straight-line distance (admissible). Dijkstra: the
// thesis's mobile-robot planner run backwards from the goal over a coarse free-space
// grid of the terrain (moving obstacles left out), where ground too tall to step
// over blocks, keep-out ground costs extra, and a move between cells that climbs or
// drops more than a step allows is not taken, so the search is led around walls and
// up stairs from the front, but may still step over low obstacles. With `heading`,
// the Dijkstra estimate also charges a foot that faces away from the grid path's
// direction the cheaper of turning towards it and walking there obliquely: footstep
// lattices otherwise hold wide plateaus of states at one distance that differ only
// in heading, which A* expands in full (a robot beside a stair, facing every way).
#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <vector>

#include "engine/maps/timed_map.h"
#include "planners/footstep/footstep_types.h"

namespace sensable::planners {

enum class HeuristicKind { Euclidean, Dijkstra };

struct HeuristicOptions {
  HeuristicKind kind = HeuristicKind::Dijkstra;
  double cell = 0.05;           // Dijkstra grid cell, metres
  double keepout_factor = 3.0;  // path length multiplier through keep-out cells
  bool heading = true;          // Dijkstra: charge for facing away from the path (see above)
  double lookahead = 0.25;      // the path's direction at a cell: towards its point this far on, metres
};

// The least cost of covering a distance. One step moves the foot at most `reach` at
// a cost of at least `cheapest`; two steps (left then right, whose sideways parts
// cancel) cost at least `pair_rate` per metre they move it. Any walk of n steps
// therefore costs at least pair_rate * (d - reach) (n odd: one step apart). And it
// takes steps: the feet alternate, so after k steps the nearer foot has come at most
// reach + (k - 1) / 2 * pair_reach (k odd) or k / 2 * pair_reach (k even) closer,
// and each step costs at least `cheapest`. The larger bound is admissible.
//
// The feet's midpoint, which a both-feet goal is about, moves half the swing foot's
// travel per step. With stride s (the landing's offset from feet-together) and turn
// yaw, the swing foot travels at most |s_i| + |s_i-1| + stance_width * |yaw_i-1|, so
// after k steps the midpoint has come at most head_start + sum(|s_i| + w/2 |yaw_i|)
// + k * stride_slack (lattice snapping) closer, and since a step costs step_cost +
// distance_weight |s| + turn_weight |yaw|, the walk costs at least k * step_cost +
// stride_rate * (that sum), where k steps of at most stride_max (+ slack) must cover it.
//
// Heading: turning costs at least `turn_rate` per radian beyond the progress a step
// makes, and walking at an angle to the sole, without turning, at least
// obliqueRate(angle) per metre (pair_rate straight ahead, more to the side).
struct StepProgress {
  static constexpr int kAngleBins = 32;
  double reach = 0.3, pair_reach = 0.6, cheapest = 1, pair_rate = 0;
  double turn_rate = 0, yaw_slack = 0;  // yaw_slack: heading error that costs nothing (lattice snapping)
  double step_cost = 1, stride_rate = 0, stride_max = 0.3, stride_slack = 0;
  std::vector<double> head_starts;  // by action: what the step that led to a state gives the midpoint's next move
  std::array<double, kAngleBins> oblique{};  // per bin of the angle between walk and sole, centred on bin * 2pi / bins
  double cost(double metres) const { return std::max(pair_rate * std::max(0.0, metres - reach), cheapest * steps(metres)); }
  // The fewest steps that bring a foot `metres` closer (see above).
  int steps(double metres) const;
  // The least cost of bringing the feet's midpoint `metres` closer when the step that
  // led here was `action` (-1: unknown, the most any step gives).
  double midpointCost(double metres, int action) const;
  double obliqueRate(double angle) const;
  // The extra cost of heading off by `angle` (radians) with `metres` still to go.
  double headingCost(double angle, double metres) const;
};

// What the robot's legs allow, for the Dijkstra grid.
struct TerrainLimits {
  double leg_clearance = 0.1, step_up = 0.15, step_down = 0.15;
};

// Cost terms in the Dijkstra estimate (thesis Fig. 8.16): per coarse cell, the least
// a term charges a step whose torso lands there (CostTerm::torsoCostBounds). The torso
// moves at most `torso_advance` a step, so with the bounds first lowered to their
// minimum within that radius, every stretch of a walk `torso_advance` long holds a
// step that pays at least the lowered bound anywhere along it: a second Dijkstra over
// bound / torso_advance per metre gives a cost-to-go that stays admissible for the
// terms (up to how finely the term sampled its bounds). It is added to the step
// costs' estimate; a third Dijkstra charges both on one route, and the estimate is
// the larger of the two. Heading-dependent terms
// (visibility) have no useful bound here: they give none.
struct TermBounds {
  Eigen::MatrixXf per_cell;   // on the heuristic's grid (Heuristic::grid())
  double torso_advance = 0.3; // metres, StepProgress::stride_max + stride_slack
};

class Heuristic {
 public:
  Heuristic(const maps::TimedMap& map, const Goal& goal, const StepProgress& progress, const TerrainLimits& limits,
            const HeuristicOptions& options);
  // The coarse grid of the Dijkstra estimate (empty for the Euclidean one).
  const maps::GridGeometry& grid() const { return grid_; }
  // Adds the terms' part (see TermBounds); Dijkstra only.
  void addTermBounds(const TermBounds& bounds);
  // The terms' part of the estimate at a foot (0 without bounds).
  double termCost(const Eigen::Vector2d& foot) const;
  double operator()(const Foothold& foot) const;
  const StepProgress& progress() const { return progress_; }
  // Metres to the goal region along the grid (+inf where it cannot be reached).
  double distance(const Eigen::Vector2d& foot) const;

 private:
  Goal goal_;
  StepProgress progress_;
  HeuristicOptions options_;
  maps::GridGeometry grid_;
  Eigen::MatrixXf distance_;   // metres to the goal region, per coarse cell
  Eigen::MatrixXf direction_;  // the path's heading from each cell, radians (NaN in the goal region)
  Eigen::MatrixXf factor_;     // per cell: path length factor, +inf where blocked
  Eigen::MatrixXf level_;      // per cell, its ground height
  std::vector<int> goal_cells_;
  TerrainLimits limits_;
  Eigen::MatrixXf term_cost_;  // the terms' cost-to-go per cell (empty: none)
  Eigen::MatrixXf term_rate_;  // the terms' lowered bounds per metre
  Eigen::MatrixXf combined_;   // step costs at pair_rate per metre and the terms, on one route
  // The estimate `steps_estimate` of the step costs, with the terms' part.
  double withTerms(const Eigen::Vector2d& foot, double steps_estimate) const;
  // The cell a foot falls in, or its nearest neighbour the goal can be reached from;
  // its distance is `metres` (+inf if none).
  maps::Cell lookup(const Eigen::Vector2d& foot, double& metres) const;
  // Cost-to-go from the goal cells at `rate` per metre over passable cells; with
  // `next`, the cell each path moves on to.
  Eigen::MatrixXf dijkstra(const Eigen::MatrixXf& rate, std::vector<int>* next) const;
};

}  // namespace sensable::planners

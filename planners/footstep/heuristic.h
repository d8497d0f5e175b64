#pragma once
// Cost-to-go estimates in step-cost units, from a distance to the goal region by
// StepProgress. Euclidean: the straight-line distance (admissible). Dijkstra: the thesis's mobile-robot planner run backwards from the
// goal over a coarse free-space grid of the terrain (moving obstacles left out),
// where ground too tall to step over blocks, keep-out ground costs extra, and a move
// between cells that climbs or drops more than a step allows is not taken, so the
// search is led around walls and up stairs from the front, but may still step over
// low obstacles.
#include <Eigen/Core>

#include <algorithm>

#include "engine/maps/timed_map.h"
#include "planners/footstep/footstep_types.h"

namespace sensable::planners {

enum class HeuristicKind { Euclidean, Dijkstra };

struct HeuristicOptions {
  HeuristicKind kind = HeuristicKind::Dijkstra;
  double cell = 0.05;           // Dijkstra grid cell, metres
  double keepout_factor = 3.0;  // path length multiplier through keep-out cells
};

// The least cost of covering a distance. One step moves the foot at most `reach` at
// a cost of at least `cheapest`; two steps (left then right, whose sideways parts
// cancel) cost at least `pair_rate` per metre they move it. Any walk of n steps
// therefore costs at least pair_rate * (d - reach) (n odd: one step apart) and
// cheapest * d / reach, and the larger of the two is admissible.
struct StepProgress {
  double reach = 0.3, cheapest = 1, pair_rate = 0;
  double cost(double metres) const {
    return std::max(pair_rate * std::max(0.0, metres - reach), cheapest * metres / reach);
  }
};

// What the robot's legs allow, for the Dijkstra grid.
struct TerrainLimits {
  double leg_clearance = 0.1, step_up = 0.15, step_down = 0.15;
};

class Heuristic {
 public:
  Heuristic(const maps::TimedMap& map, const Goal& goal, const StepProgress& progress, const TerrainLimits& limits,
            const HeuristicOptions& options);
  double operator()(const Eigen::Vector2d& foot) const;
  // Metres to the goal region along the grid (+inf where it cannot be reached).
  double distance(const Eigen::Vector2d& foot) const;

 private:
  Goal goal_;
  StepProgress progress_;
  HeuristicOptions options_;
  maps::GridGeometry grid_;
  Eigen::MatrixXf distance_;  // metres to the goal region, per coarse cell
};

}  // namespace sensable::planners

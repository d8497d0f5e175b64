#pragma once
// A cost-to-go over torso position and heading, for costs that depend on where the
// torso faces (the visibility term, thesis §8.2). The thesis leaves visibility out of
// its heuristic because that grid has no heading (§8.5: "orientation is ignored when
// constructing heuristics"); the Dijkstra heuristic here does the same. Without it a
// search that must circle the stairs facing them expands most of the map at every
// heading before it finds that route (bench perception-footsteps: no plan to the goal
// in 10 s). This guide adds the heading: a backward Dijkstra over (cell, heading bin)
// where the torso walks to its 8 neighbours at the pair rate for that direction
// relative to its heading (StepProgress::obliqueRate), turns in place at turn_weight
// per radian, and pays each term's torsoPoseCost for every step it spends there: a
// step carries the torso at most advance(angle) metres, or max_turn radians. It
// climbs and descends only facing the step (within 30 degrees), as the feet must:
// from beside a stair the search otherwise tries every heading at its foot. And it
// turns only where the ground is level for `turn_room` all round: not on a tread.
//
// It is an estimate, not a bound: steps that walk and turn at once pay for both here,
// and cells are coarse. With it the planner's suboptimality bound no longer holds;
// the search takes the larger of it and the admissible heuristic.
#include <Eigen/Core>

#include <array>
#include <vector>

#include "planners/footstep/cost_term.h"
#include "planners/footstep/heuristic.h"

namespace sensable::planners {

struct TorsoGuideOptions {
  bool enabled = false;
  double cell = 0.1;      // metres
  int heading_bins = 24;  // 15 degrees
  double turn_room = 0.2; // metres of level ground all round a cell for the torso to turn there
};

// What a step can do to the torso, from the robot's actions.
struct TorsoMotion {
  static constexpr int kAngleBins = StepProgress::kAngleBins;
  std::array<double, kAngleBins> advance{};  // metres a step at most, per angle between walk and heading
  double max_turn = 0.2;                    // radians a step at most
  double turn_rate = 0.3;                   // cost per radian of torso turn (PlannerOptions::turn_weight)
  double advanceAt(double angle) const;
};

class TorsoGuide {
 public:
  // `base` gives the places the goal can be reached from (its distance is finite);
  // `terms` those with a torsoPoseCost or torsoCostBounds.
  TorsoGuide(const Heuristic& base, const Goal& goal, const StepProgress& progress, const TorsoMotion& motion, const TerrainLimits& limits,
             const CostTerms& terms, const maps::GridMap& terrain, const TorsoGuideOptions& options);
  ~TorsoGuide();
  // The estimate with the torso at (x, y, heading); 0 off the grid, and where the
  // guide's coarse moves cannot reach the goal the largest it gives anywhere (the
  // feet may still find a way: such a torso is made the least promising, not cut).
  double operator()(const maps::Pose2& torso) const;

 private:
  int index(int row, int col, int bin) const { return (row * grid_.cols + col) * bins_ + bin; }
  maps::GridGeometry grid_;
  int bins_ = 24;
  std::vector<float> cost_;  // per (cell, bin)
  double worst_ = 0;         // the largest finite cost
};

}  // namespace sensable::planners

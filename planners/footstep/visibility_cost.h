#pragma once
// The thesis's visibility cost as a footstep cost term (§8.2, eqs. 8.4-8.8): after a
// step the torso stands at the mean of the two feet, turned to their mean heading, and
// the head camera `camera_height` above it must turn by some yaw and pitch to centre
// the target. Inside the head's limits that costs nothing; beyond them it rises
// exponentially to c = 10, and a target out of view costs c (view_measures.h).
//
// Steps that land on `low_cost_regions` (the treads of the stairs being climbed,
// §8.4.2) cost `low_cost` instead: once the robot commits to climbing, the stairs leave
// the view whatever it does, and the search should not shy away from them.
//
// Costs are cached per torso cell (`cache_cell` metres) and heading bin: a search
// meets the same stance over and over. The cache is the object's own state, so one
// term serves one search at a time; setTarget empties it.
#include <Eigen/Core>

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "engine/visibility/view_measures.h"
#include "planners/footstep/cost_term.h"

namespace sensable::planners {

struct VisibilityCostOptions {
  double camera_height = 1.4;  // metres above the torso's ground (HRP-2's head camera)
  double weight = 1.0;         // the cost term's factor
  double cache_cell = 0.02;    // metres
  int yaw_bins = 72;           // heading bins of the cache (5 degrees)
  visibility::VisibilityCostOptions cost;  // head limits, field of view, c
  std::vector<maps::Polygon> low_cost_regions;  // world frame
  double low_cost = 0;
};

class VisibilityCost : public CostTerm {
 public:
  VisibilityCost(const Eigen::Vector3d& target, const VisibilityCostOptions& options = {});
  std::string name() const override { return "visibility"; }
  double cost(const Foothold& stance, const Foothold& step, const maps::MapAtTime& map) const override;

  // The torso's cost for the torso guide; on the low-cost regions, the low cost.
  std::optional<double> torsoPoseCost(const maps::Pose2& torso, double ground) const override;

  // The target moved (a tracked object): forget every cached cost.
  void setTarget(const Eigen::Vector3d& target);
  // The cost with the torso at `torso` (x, y, heading) on ground of height `ground`.
  double torsoCost(const maps::Pose2& torso, double ground) const;
  std::size_t cachedCosts() const { return cache_.size(); }

 private:
  bool onLowCost(const Eigen::Vector2d& point) const;  // in one of low_cost_regions
  Eigen::Vector3d target_;
  VisibilityCostOptions options_;
  mutable std::unordered_map<std::uint64_t, double> cache_;
};

}  // namespace sensable::planners

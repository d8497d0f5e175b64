#pragma once
// The thesis's occlusion cost as a footstep cost term (§8.5): how much of the target
// the rest of the scene hides from the head camera, `camera_height` above the torso
// (the feet's mean) and aimed at the target. 0 % hidden costs 0, 100 % (or a target
// not seen at all) costs 10. The GPU visibility engine answers: prepare() gathers the
// torso cells of an expansion's steps that are not cached yet and asks for all of them
// in one batch. The cache is by torso cell alone, as the thesis's is: the head turns
// to the target whatever the heading, and the heading is the visibility term's.
#include <Eigen/Core>

#include <cstdint>
#include <unordered_map>

#include "engine/maps/grid_map.h"
#include "engine/visibility/visibility.h"
#include "planners/footstep/cost_term.h"

namespace sensable::visibility {
class VisibilityEngine;
}

namespace sensable::planners {

struct OcclusionCostOptions {
  double camera_height = 1.4;  // metres above the torso's ground
  double weight = 1.0;
  double cache_cell = 0.05;  // metres
  double full_cost = 10;     // of a wholly hidden target
  // The heuristic's samples (torsoCostBounds), metres apart: the costmap the thesis's
  // backward search reads (Fig. 8.16), coarser than the search's own cells.
  double heuristic_cell = 0.1;
};

class OcclusionCost : public CostTerm {
 public:
  // `query` names the target (its index in the engine's scene) and the camera;
  // `target` is the point the camera aims at, the target's centre.
  OcclusionCost(visibility::VisibilityEngine& engine, const visibility::VisibilityQuery& query, const Eigen::Vector3d& target,
                const OcclusionCostOptions& options = {});
  std::string name() const override { return "occlusion"; }
  void prepare(std::span<const StepPair> steps) const override;
  double cost(const Foothold& stance, const Foothold& step, const maps::MapAtTime& map) const override;
  // The least sampled cost within one sample spacing of each cell: the samples are
  // taken `heuristic_cell` apart on the terrain's ground, in batches, and kept until
  // the target moves.
  std::optional<Eigen::MatrixXf> torsoCostBounds(const maps::GridGeometry& grid, const maps::GridMap& terrain) const override;

  // The target moved: forget every cached cost.
  void setTarget(const Eigen::Vector3d& target);
  // The cost with the torso at (x, y) on ground of height `ground`.
  double torsoCost(const Eigen::Vector2d& torso, double ground) const;
  std::size_t batches() const { return batches_; }      // engine submissions so far
  std::size_t evaluated() const { return cache_.size(); }  // torso cells answered

 private:
  struct Samples {
    maps::GridGeometry grid;  // sample points at its cells' corners
    Eigen::MatrixXf cost;
  };
  std::uint64_t key(const Eigen::Vector2d& torso, double ground) const;
  visibility::Viewpoint viewpoint(std::uint64_t key) const;
  void evaluate(const std::vector<std::uint64_t>& keys) const;
  std::vector<double> costs(const std::vector<visibility::Viewpoint>& views) const;
  const Samples& samples(const maps::GridGeometry& grid, const maps::GridMap& terrain) const;

  visibility::VisibilityEngine& engine_;
  visibility::VisibilityQuery query_;
  Eigen::Vector3d target_;
  OcclusionCostOptions options_;
  mutable std::unordered_map<std::uint64_t, double> cache_;
  mutable std::size_t batches_ = 0;
  mutable std::optional<Samples> samples_;
};

}  // namespace sensable::planners

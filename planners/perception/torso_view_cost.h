#pragma once
// Footstep cost terms that ask how well the head camera sees the target from a torso
// position (thesis §8.5, and a measure beyond it). The camera stands `camera_height`
// above the torso (the feet's mean) and is aimed at the target: the head turns to it
// whatever the heading, and the heading is the visibility term's. prepare() gathers
// the torso cells of an expansion's steps that are not cached yet and measures all of
// them in one batch. The cache is by torso cell alone, as the thesis's is.
//
// - OcclusionCost (§8.5): how much of the target the rest of the scene hides, from
//   the GPU visibility engine. 0 % hidden costs 0, 100 % (or a target not seen at
//   all) costs `full_cost` (10).
// - CovarianceCost (beyond the thesis): the edge tracker's predicted translation
//   deviation there (predicted_covariance.h), `full_cost` at `sd_limit` and beyond.
#include <Eigen/Core>

#include <cstdint>
#include <unordered_map>

#include "engine/maps/grid_map.h"
#include "engine/visibility/visibility.h"
#include "planners/footstep/cost_term.h"

namespace sensable::visibility {
class VisibilityEngine;
class CovariancePredictor;
}

namespace sensable::planners {

struct TorsoViewOptions {
  double camera_height = 1.4;  // metres above the torso's ground
  double weight = 1.0;
  double cache_cell = 0.1;  // metres
  double full_cost = 10;     // of the worst view
  // The heuristic's samples (torsoCostBounds), metres apart: the costmap the thesis's
  // backward search reads (Fig. 8.16), coarser than the search's own cells.
  double heuristic_cell = 0.2;
  // When an expansion needs new cells, the cells this far round them come in the
  // same batch (0: only those asked for).
  double prefetch_radius = 0.3;
};

class TorsoViewCost : public CostTerm {
 public:
  void prepare(std::span<const StepPair> steps) const override;
  double cost(const Foothold& stance, const Foothold& step, const maps::MapAtTime& map) const override;
  // The least cost of the samples around each cell on ground within a stair's rise
  // of its own (a bound up to how finely it is sampled): the samples are
  // taken `heuristic_cell` apart on the terrain's ground, in batches, and kept until
  // the target moves.
  std::optional<Eigen::MatrixXf> torsoCostBounds(const maps::GridGeometry& grid, const maps::GridMap& terrain) const override;

  // The target moved: forget every cached cost.
  void setTarget(const Eigen::Vector3d& target);
  // The cost with the torso at (x, y) on ground of height `ground`.
  double torsoCost(const Eigen::Vector2d& torso, double ground) const;
  std::size_t batches() const { return batches_; }      // measurements so far
  std::size_t evaluated() const { return cache_.size(); }  // torso cells answered

 protected:
  // `what` names the term in error messages.
  TorsoViewCost(const std::string& what, const Eigen::Vector3d& target, const TorsoViewOptions& options);
  // The costs of views, `weight` and `full_cost` applied; one batch.
  virtual std::vector<double> measure(const std::vector<visibility::Viewpoint>& views) const = 0;
  const TorsoViewOptions& options() const { return options_; }

 private:
  struct Samples {
    maps::GridGeometry grid;  // sample points at its cells' corners
    Eigen::MatrixXf cost, ground;
  };
  std::uint64_t key(const Eigen::Vector2d& torso, double ground) const;
  visibility::Viewpoint viewpoint(std::uint64_t key) const;
  visibility::Viewpoint viewFrom(const Eigen::Vector3d& eye) const;
  void evaluate(const std::vector<std::uint64_t>& keys) const;
  std::vector<double> costs(const std::vector<visibility::Viewpoint>& views) const;
  const Samples& samples(const maps::GridGeometry& grid, const maps::GridMap& terrain) const;

  std::string what_;
  Eigen::Vector3d target_;
  TorsoViewOptions options_;
  mutable std::unordered_map<std::uint64_t, double> cache_;
  mutable std::size_t batches_ = 0;
  mutable std::optional<Samples> samples_;
};

class OcclusionCost : public TorsoViewCost {
 public:
  // `query` names the target (its index in the engine's scene) and the camera;
  // `target` is the point the camera aims at, the target's centre.
  OcclusionCost(visibility::VisibilityEngine& engine, const visibility::VisibilityQuery& query, const Eigen::Vector3d& target,
                const TorsoViewOptions& options = {});
  std::string name() const override { return "occlusion"; }

 private:
  std::vector<double> measure(const std::vector<visibility::Viewpoint>& views) const override;
  visibility::VisibilityEngine& engine_;
  visibility::VisibilityQuery query_;
};

class CovarianceCost : public TorsoViewCost {
 public:
  // As OcclusionCost, the predictor in place of the engine; `sd_limit` metres of
  // predicted translation deviation cost full_cost.
  CovarianceCost(const visibility::CovariancePredictor& predictor, const visibility::VisibilityQuery& query, const Eigen::Vector3d& target,
                 double sd_limit, const TorsoViewOptions& options = {});
  std::string name() const override { return "covariance"; }

 private:
  std::vector<double> measure(const std::vector<visibility::Viewpoint>& views) const override;
  const visibility::CovariancePredictor& predictor_;
  visibility::VisibilityQuery query_;
  double sd_limit_;
};

}  // namespace sensable::planners

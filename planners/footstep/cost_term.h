#pragma once
// Pluggable step costs: the search adds every term's cost to each step's own. The
// perception-aware terms (visibility, occlusion) implement this interface beside the
// engine and are handed in; the search never changes for them.
#include <Eigen/Core>

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/maps/timed_map.h"
#include "planners/footstep/footstep_types.h"

namespace sensable::planners {

// A step as the cost terms see it: the foot it pushes off, and where the other lands.
struct StepPair {
  Foothold stance, step;
};

class CostTerm {
 public:
  virtual ~CostTerm() = default;
  virtual std::string name() const = 0;
  // The steps an expansion is about to cost, all at once, before cost() is asked for
  // each: a term that answers in batches evaluates them here. Nothing by default.
  virtual void prepare(std::span<const StepPair> steps) const { (void)steps; }
  // The cost of landing `step` (from `stance`, the foot it pushes off) at its arrival
  // time on `map`. Must be finite and not negative.
  virtual double cost(const Foothold& stance, const Foothold& step, const maps::MapAtTime& map) const = 0;
  // For the heuristic (heuristic.h): per cell of `grid`, at least what this term
  // charges a step that puts the torso (the feet's mean) in the cell, whatever the
  // feet's headings; nullopt: the term adds nothing to the heuristic.
  virtual std::optional<Eigen::MatrixXf> torsoCostBounds(const maps::GridGeometry& grid, const maps::GridMap& terrain) const {
    (void)grid, (void)terrain;
    return std::nullopt;
  }
  // For the torso guide (torso_guide.h): what this term charges a step that leaves the
  // torso at `torso` (x, y, heading) on ground of height `ground`, for terms that
  // depend on the heading; nullopt: none.
  virtual std::optional<double> torsoPoseCost(const maps::Pose2& torso, double ground) const {
    (void)torso, (void)ground;
    return std::nullopt;
  }
};

// A map layer averaged under the sole, times a weight (the thesis's costmaps).
class LayerCost : public CostTerm {
 public:
  LayerCost(std::string layer, double weight, maps::Polygon sole)
      : layer_(std::move(layer)), weight_(weight), sole_(std::move(sole)) {}
  std::string name() const override { return "layer:" + layer_; }
  double cost(const Foothold&, const Foothold& step, const maps::MapAtTime& map) const override {
    return weight_ * map.meanOf(layer_, maps::transformed(sole_, step.pose));
  }

 private:
  std::string layer_;
  double weight_;
  maps::Polygon sole_;
};

using CostTerms = std::vector<std::shared_ptr<const CostTerm>>;

}  // namespace sensable::planners

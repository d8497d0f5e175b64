#include "planners/perception/occlusion_cost.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"
#include "engine/render/trajectory.h"
#include "engine/visibility/visibility_engine.h"

namespace sensable::planners {
namespace {

// 21 bits per coordinate, two's complement: +-10 km at 5 cm.
constexpr std::uint64_t kMask = (1u << 21) - 1;

std::int64_t field(std::uint64_t key, int shift) {
  const std::int64_t v = std::int64_t((key >> shift) & kMask);
  return v >= std::int64_t(1) << 20 ? v - (std::int64_t(1) << 21) : v;
}

Eigen::Vector2d torsoOf(const StepPair& pair) {
  return (pair.stance.pose.position() + pair.step.pose.position()) / 2;
}

}  // namespace

OcclusionCost::OcclusionCost(visibility::VisibilityEngine& engine, const visibility::VisibilityQuery& query, const Eigen::Vector3d& target,
                             const OcclusionCostOptions& options)
    : engine_(engine), query_(query), target_(target), options_(options) {
  if (!target.allFinite()) throw InputError("occlusion cost", "target", "is not finite");
  if (!(options.camera_height > 0) || !std::isfinite(options.camera_height))
    throw InputError("occlusion cost", "camera_height", "must be positive and finite");
  if (!(options.weight >= 0) || !std::isfinite(options.weight)) throw InputError("occlusion cost", "weight", "must be finite and not negative");
  if (!(options.cache_cell > 0)) throw InputError("occlusion cost", "cache_cell", "must be positive");
}

void OcclusionCost::setTarget(const Eigen::Vector3d& target) {
  if (!target.allFinite()) throw InputError("occlusion cost", "target", "is not finite");
  target_ = target;
  cache_.clear();
}

std::uint64_t OcclusionCost::key(const Eigen::Vector2d& torso, double ground) const {
  const auto cell = [&](double v) { return std::uint64_t(std::llround(v / options_.cache_cell)) & kMask; };
  return cell(torso.x()) << 42 | cell(torso.y()) << 21 | cell(ground);
}

// The camera over the cell's centre, aimed at the target: the value of every torso in
// the cell, whichever of them came first.
visibility::Viewpoint OcclusionCost::viewpoint(std::uint64_t k) const {
  const Eigen::Vector3d eye(double(field(k, 42)) * options_.cache_cell, double(field(k, 21)) * options_.cache_cell,
                            double(field(k, 0)) * options_.cache_cell + options_.camera_height);
  visibility::Viewpoint view;
  view.cam_T_world = render::lookAt(eye, target_).inverse();
  return view;
}

void OcclusionCost::evaluate(const std::vector<std::uint64_t>& keys) const {
  for (std::size_t first = 0; first < keys.size(); first += visibility::VisibilityEngine::kMaxBatch) {
    const std::size_t count = std::min(visibility::VisibilityEngine::kMaxBatch, keys.size() - first);
    std::vector<visibility::Viewpoint> views;
    for (std::size_t i = 0; i < count; ++i) views.push_back(viewpoint(keys[first + i]));
    const std::vector<visibility::ViewVisibility> seen = engine_.evaluate(query_, views);
    ++batches_;
    for (std::size_t i = 0; i < count; ++i) {
      const double hidden = seen[i].target_pixels > 0 ? 1 - seen[i].unoccluded : 1;
      cache_[keys[first + i]] = options_.weight * options_.full_cost * hidden;
    }
  }
}

void OcclusionCost::prepare(std::span<const StepPair> steps) const {
  std::vector<std::uint64_t> missing;
  for (const StepPair& pair : steps) {
    const std::uint64_t k = key(torsoOf(pair), (pair.stance.z + pair.step.z) / 2);
    if (!cache_.count(k) && std::find(missing.begin(), missing.end(), k) == missing.end()) missing.push_back(k);
  }
  evaluate(missing);
}

double OcclusionCost::torsoCost(const Eigen::Vector2d& torso, double ground) const {
  const std::uint64_t k = key(torso, ground);
  if (!cache_.count(k)) evaluate({k});
  return cache_.at(k);
}

double OcclusionCost::cost(const Foothold& stance, const Foothold& step, const maps::MapAtTime&) const {
  return torsoCost(torsoOf({stance, step}), (stance.z + step.z) / 2);
}

}  // namespace sensable::planners

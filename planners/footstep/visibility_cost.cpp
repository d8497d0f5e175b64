#include "planners/footstep/visibility_cost.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"

namespace sensable::planners {

VisibilityCost::VisibilityCost(const Eigen::Vector3d& target, const VisibilityCostOptions& options)
    : target_(target), options_(options) {
  if (!target.allFinite()) throw InputError("visibility cost", "target", "is not finite");
  if (!(options.camera_height > 0) || !std::isfinite(options.camera_height))
    throw InputError("visibility cost", "camera_height", "must be positive and finite");
  if (!(options.weight >= 0) || !std::isfinite(options.weight)) throw InputError("visibility cost", "weight", "must be finite and not negative");
  if (!(options.cache_cell > 0)) throw InputError("visibility cost", "cache_cell", "must be positive");
  if (options.yaw_bins < 1) throw InputError("visibility cost", "yaw_bins", "must be at least 1");
  if (!(options.low_cost >= 0) || !std::isfinite(options.low_cost)) throw InputError("visibility cost", "low_cost", "must be finite and not negative");
}

void VisibilityCost::setTarget(const Eigen::Vector3d& target) {
  if (!target.allFinite()) throw InputError("visibility cost", "target", "is not finite");
  target_ = target;
  cache_.clear();
}

double VisibilityCost::torsoCost(const maps::Pose2& torso, double ground) const {
  // The cached value is that of the bin's centre, so a cost never depends on which
  // stance of the bin came first.
  const long long cx = std::llround(torso.x / options_.cache_cell), cy = std::llround(torso.y / options_.cache_cell);
  const double bin = 2 * EIGEN_PI / options_.yaw_bins;
  const long long cyaw = std::llround(maps::wrapAngle(torso.yaw) / bin) % options_.yaw_bins;
  const long long cz = std::llround(ground / options_.cache_cell);
  const std::uint64_t key = (std::uint64_t(cx & 0xffff) << 48) | (std::uint64_t(cy & 0xffff) << 32) |
                            (std::uint64_t(cz & 0xffff) << 16) | std::uint64_t((cyaw + options_.yaw_bins) % options_.yaw_bins);
  if (const auto found = cache_.find(key); found != cache_.end()) return found->second;
  Eigen::Isometry3d world_T_head = Eigen::Isometry3d::Identity();
  world_T_head.linear() = Eigen::AngleAxisd(double(cyaw) * bin, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  world_T_head.translation() =
      Eigen::Vector3d(double(cx) * options_.cache_cell, double(cy) * options_.cache_cell, double(cz) * options_.cache_cell + options_.camera_height);
  const double value = options_.weight * visibility::visibilityCost(visibility::headAnglesTo(world_T_head, target_), options_.cost);
  cache_.emplace(key, value);
  return value;
}

bool VisibilityCost::onLowCost(const Eigen::Vector2d& point) const {
  return std::any_of(options_.low_cost_regions.begin(), options_.low_cost_regions.end(),
                     [&](const maps::Polygon& region) { return maps::contains(region, point); });
}

std::optional<double> VisibilityCost::torsoPoseCost(const maps::Pose2& torso, double ground) const {
  return onLowCost(torso.position()) ? options_.weight * options_.low_cost : torsoCost(torso, ground);
}

double VisibilityCost::cost(const Foothold& stance, const Foothold& step, const maps::MapAtTime&) const {
  if (onLowCost(step.pose.position())) return options_.weight * options_.low_cost;
  return torsoCost(torsoBetween(stance, step), (stance.z + step.z) / 2);
}

}  // namespace sensable::planners

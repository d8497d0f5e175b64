#include "planners/perception/occlusion_cost.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
  if (!(options.heuristic_cell > 0)) throw InputError("occlusion cost", "heuristic_cell", "must be positive");
}

void OcclusionCost::setTarget(const Eigen::Vector3d& target) {
  if (!target.allFinite()) throw InputError("occlusion cost", "target", "is not finite");
  target_ = target;
  cache_.clear();
  samples_.reset();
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

std::vector<double> OcclusionCost::costs(const std::vector<visibility::Viewpoint>& views) const {
  std::vector<double> out;
  out.reserve(views.size());
  for (std::size_t first = 0; first < views.size(); first += visibility::VisibilityEngine::kMaxBatch) {
    const std::size_t count = std::min(visibility::VisibilityEngine::kMaxBatch, views.size() - first);
    const std::vector<visibility::Viewpoint> batch(views.begin() + std::ptrdiff_t(first), views.begin() + std::ptrdiff_t(first + count));
    const std::vector<visibility::ViewVisibility> seen = engine_.evaluate(query_, batch);
    ++batches_;
    for (const visibility::ViewVisibility& v : seen) {
      const double hidden = v.target_pixels > 0 ? 1 - v.unoccluded : 1;
      out.push_back(options_.weight * options_.full_cost * hidden);
    }
  }
  return out;
}

void OcclusionCost::evaluate(const std::vector<std::uint64_t>& keys) const {
  std::vector<visibility::Viewpoint> views;
  views.reserve(keys.size());
  for (std::uint64_t k : keys) views.push_back(viewpoint(k));
  const std::vector<double> answered = costs(views);
  for (std::size_t i = 0; i < keys.size(); ++i) cache_[keys[i]] = answered[i];
}

const OcclusionCost::Samples& OcclusionCost::samples(const maps::GridGeometry& grid, const maps::GridMap& terrain) const {
  const double spacing = std::max(options_.heuristic_cell, grid.resolution);
  const Eigen::Vector2d extent = grid.extentMax() - grid.origin;
  const maps::GridGeometry want{spacing, grid.origin, int(std::ceil(extent.y() / spacing)) + 1, int(std::ceil(extent.x() / spacing)) + 1};
  if (samples_ && samples_->grid.resolution == want.resolution && samples_->grid.origin == want.origin && samples_->grid.rows == want.rows &&
      samples_->grid.cols == want.cols)
    return *samples_;
  std::vector<visibility::Viewpoint> views;
  for (int r = 0; r < want.rows; ++r)
    for (int c = 0; c < want.cols; ++c) {
      // Sample points at the grid lines' crossings, so the samples bracket each cell.
      const Eigen::Vector2d at = want.origin + spacing * Eigen::Vector2d(c, r);
      const double ground = terrain.at(maps::kHeight, at).value_or(0.0f);
      visibility::Viewpoint view;
      view.cam_T_world = render::lookAt(Eigen::Vector3d(at.x(), at.y(), ground + options_.camera_height), target_).inverse();
      views.push_back(view);
    }
  const std::vector<double> answered = costs(views);
  Samples s{want, Eigen::MatrixXf(want.rows, want.cols)};
  for (int r = 0; r < want.rows; ++r)
    for (int c = 0; c < want.cols; ++c) s.cost(r, c) = float(answered[std::size_t(r * want.cols + c)]);
  samples_ = std::move(s);
  return *samples_;
}

std::optional<Eigen::MatrixXf> OcclusionCost::torsoCostBounds(const maps::GridGeometry& grid, const maps::GridMap& terrain) const {
  const Samples& s = samples(grid, terrain);
  Eigen::MatrixXf bounds(grid.rows, grid.cols);
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c) {
      // The samples within one spacing of the cell's square.
      const Eigen::Vector2d lo = grid.origin + grid.resolution * Eigen::Vector2d(c, r);
      const Eigen::Vector2d hi = lo + Eigen::Vector2d::Constant(grid.resolution);
      const int c0 = std::max(0, int(std::floor((lo.x() - s.grid.origin.x()) / s.grid.resolution)) - 1);
      const int r0 = std::max(0, int(std::floor((lo.y() - s.grid.origin.y()) / s.grid.resolution)) - 1);
      const int c1 = std::min(s.grid.cols - 1, int(std::ceil((hi.x() - s.grid.origin.x()) / s.grid.resolution)) + 1);
      const int r1 = std::min(s.grid.rows - 1, int(std::ceil((hi.y() - s.grid.origin.y()) / s.grid.resolution)) + 1);
      float least = std::numeric_limits<float>::infinity();
      for (int sr = r0; sr <= r1; ++sr)
        for (int sc = c0; sc <= c1; ++sc) least = std::min(least, s.cost(sr, sc));
      bounds(r, c) = std::isfinite(least) ? least : 0.0f;
    }
  return bounds;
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

#include "planners/perception/torso_view_cost.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/core/error.h"
#include "engine/render/trajectory.h"
#include "engine/visibility/predicted_covariance.h"
#include "engine/visibility/visibility_engine.h"

namespace sensable::planners {
namespace {

// 21 bits per coordinate, two's complement: +-10 km at 5 cm.
constexpr std::uint64_t kMask = (1u << 21) - 1;
// Metres of ground height between a cell and the samples that bound it: about a stair's rise.
constexpr float kGroundReach = 0.2f;

std::int64_t field(std::uint64_t key, int shift) {
  const std::int64_t v = std::int64_t((key >> shift) & kMask);
  return v >= std::int64_t(1) << 20 ? v - (std::int64_t(1) << 21) : v;
}

Eigen::Vector2d torsoOf(const StepPair& pair) { return torsoBetween(pair.stance, pair.step).position(); }

}  // namespace

TorsoViewCost::TorsoViewCost(const std::string& what, const Eigen::Vector3d& target, const TorsoViewOptions& options)
    : what_(what), target_(target), options_(options) {
  if (!target.allFinite()) throw InputError(what, "target", "is not finite");
  if (!(options.camera_height > 0) || !std::isfinite(options.camera_height)) throw InputError(what, "camera_height", "must be positive and finite");
  if (!(options.weight >= 0) || !std::isfinite(options.weight)) throw InputError(what, "weight", "must be finite and not negative");
  if (!(options.cache_cell > 0)) throw InputError(what, "cache_cell", "must be positive");
  if (!(options.heuristic_cell > 0)) throw InputError(what, "heuristic_cell", "must be positive");
}

OcclusionCost::OcclusionCost(visibility::VisibilityEngine& engine, const visibility::VisibilityQuery& query, const Eigen::Vector3d& target,
                             const TorsoViewOptions& options)
    : TorsoViewCost("occlusion cost", target, options), engine_(engine), query_(query) {}

std::vector<double> OcclusionCost::measure(const std::vector<visibility::Viewpoint>& views) const {
  std::vector<double> out;
  for (const visibility::ViewVisibility& v : engine_.evaluate(query_, views)) {
    const double hidden = v.target_pixels > 0 ? 1 - v.unoccluded : 1;
    out.push_back(options().weight * options().full_cost * hidden);
  }
  return out;
}

CovarianceCost::CovarianceCost(const visibility::CovariancePredictor& predictor, const visibility::VisibilityQuery& query,
                               const Eigen::Vector3d& target, double sd_limit, const TorsoViewOptions& options)
    : TorsoViewCost("covariance cost", target, options), predictor_(predictor), query_(query), sd_limit_(sd_limit) {
  if (!(sd_limit > 0) || !std::isfinite(sd_limit)) throw InputError("covariance cost", "sd_limit", "must be a positive number of metres");
}

std::vector<double> CovarianceCost::measure(const std::vector<visibility::Viewpoint>& views) const {
  std::vector<double> out;
  for (const visibility::PredictedCovariance& p : predictor_.evaluate(query_, views)) {
    // An unconstrained translation (nothing seen) is infinite: the full cost.
    const double share = std::isfinite(p.translation_sd) ? std::min(1.0, p.translation_sd / sd_limit_) : 1.0;
    out.push_back(options().weight * options().full_cost * share);
  }
  return out;
}

void TorsoViewCost::setTarget(const Eigen::Vector3d& target) {
  if (!target.allFinite()) throw InputError(what_, "target", "is not finite");
  target_ = target;
  cache_.clear();
  samples_.reset();
}

std::uint64_t TorsoViewCost::key(const Eigen::Vector2d& torso, double ground) const {
  const auto cell = [&](double v) { return std::uint64_t(std::llround(v / options_.cache_cell)) & kMask; };
  return cell(torso.x()) << 42 | cell(torso.y()) << 21 | cell(ground);
}

// The camera over the cell's centre, aimed at the target: the value of every torso in
// the cell, whichever of them came first.
visibility::Viewpoint TorsoViewCost::viewpoint(std::uint64_t k) const {
  return viewFrom(Eigen::Vector3d(double(field(k, 42)) * options_.cache_cell, double(field(k, 21)) * options_.cache_cell,
                                  double(field(k, 0)) * options_.cache_cell + options_.camera_height));
}

visibility::Viewpoint TorsoViewCost::viewFrom(const Eigen::Vector3d& eye) const {
  visibility::Viewpoint view;
  view.cam_T_world = render::lookAt(eye, target_).inverse();
  return view;
}

std::vector<double> TorsoViewCost::costs(const std::vector<visibility::Viewpoint>& views) const {
  std::vector<double> out;
  out.reserve(views.size());
  for (std::size_t first = 0; first < views.size(); first += visibility::VisibilityEngine::kMaxBatch) {
    const std::size_t count = std::min(visibility::VisibilityEngine::kMaxBatch, views.size() - first);
    const std::vector<double> batch =
        measure(std::vector<visibility::Viewpoint>(views.begin() + std::ptrdiff_t(first), views.begin() + std::ptrdiff_t(first + count)));
    ++batches_;
    out.insert(out.end(), batch.begin(), batch.end());
  }
  return out;
}

void TorsoViewCost::evaluate(const std::vector<std::uint64_t>& keys) const {
  std::vector<visibility::Viewpoint> views;
  views.reserve(keys.size());
  for (std::uint64_t k : keys) views.push_back(viewpoint(k));
  const std::vector<double> answered = costs(views);
  for (std::size_t i = 0; i < keys.size(); ++i) cache_[keys[i]] = answered[i];
}

const TorsoViewCost::Samples& TorsoViewCost::samples(const maps::GridGeometry& grid, const maps::GridMap& terrain) const {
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
      views.push_back(viewFrom(Eigen::Vector3d(at.x(), at.y(), ground + options_.camera_height)));
    }
  const std::vector<double> answered = costs(views);
  Samples s{want, Eigen::MatrixXf(want.rows, want.cols), Eigen::MatrixXf(want.rows, want.cols)};
  for (int r = 0; r < want.rows; ++r)
    for (int c = 0; c < want.cols; ++c) {
      s.cost(r, c) = float(answered[std::size_t(r * want.cols + c)]);
      s.ground(r, c) = terrain.at(maps::kHeight, want.origin + spacing * Eigen::Vector2d(c, r)).value_or(0.0f);
    }
  samples_ = std::move(s);
  return *samples_;
}

std::optional<Eigen::MatrixXf> TorsoViewCost::torsoCostBounds(const maps::GridGeometry& grid, const maps::GridMap& terrain) const {
  const Samples& s = samples(grid, terrain);
  Eigen::MatrixXf bounds(grid.rows, grid.cols);
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c) {
      // The samples that bracket the cell's square, on ground a torso could stand on
      // from there (a sample on top of an obstacle sees over it, and says nothing of
      // the floor beside it).
      const Eigen::Vector2d lo = grid.origin + grid.resolution * Eigen::Vector2d(c, r);
      const Eigen::Vector2d hi = lo + Eigen::Vector2d::Constant(grid.resolution);
      const int c0 = std::max(0, int(std::floor((lo.x() - s.grid.origin.x()) / s.grid.resolution)));
      const int r0 = std::max(0, int(std::floor((lo.y() - s.grid.origin.y()) / s.grid.resolution)));
      const int c1 = std::min(s.grid.cols - 1, int(std::ceil((hi.x() - s.grid.origin.x()) / s.grid.resolution)));
      const int r1 = std::min(s.grid.rows - 1, int(std::ceil((hi.y() - s.grid.origin.y()) / s.grid.resolution)));
      const float ground = terrain.at(maps::kHeight, (lo + hi) / 2).value_or(0.0f);
      float least = std::numeric_limits<float>::infinity();
      for (int sr = r0; sr <= r1; ++sr)
        for (int sc = c0; sc <= c1; ++sc)
          if (std::abs(s.ground(sr, sc) - ground) <= kGroundReach) least = std::min(least, s.cost(sr, sc));
      bounds(r, c) = std::isfinite(least) ? least : 0.0f;  // no sample on its ground: no bound
    }
  return bounds;
}

void TorsoViewCost::prepare(std::span<const StepPair> steps) const {
  std::vector<std::uint64_t> missing;
  auto want = [&](const Eigen::Vector2d& torso, double ground) {
    const std::uint64_t k = key(torso, ground);
    if (!cache_.count(k) && std::find(missing.begin(), missing.end(), k) == missing.end()) missing.push_back(k);
  };
  for (const StepPair& pair : steps) want(torsoOf(pair), (pair.stance.z + pair.step.z) / 2);
  if (missing.empty()) return;
  // A submission costs far more than a few more views in it: once one is needed,
  // the cells round the new ones come too, where the next expansions will look.
  const int ring = int(std::lround(options_.prefetch_radius / options_.cache_cell));
  const std::size_t asked = missing.size();
  for (std::size_t i = 0; i < asked; ++i) {
    const std::uint64_t k = missing[i];
    const Eigen::Vector2d centre(double(field(k, 42)) * options_.cache_cell, double(field(k, 21)) * options_.cache_cell);
    const double ground = double(field(k, 0)) * options_.cache_cell;
    for (int dy = -ring; dy <= ring; ++dy)
      for (int dx = -ring; dx <= ring; ++dx) want(centre + options_.cache_cell * Eigen::Vector2d(dx, dy), ground);
  }
  evaluate(missing);
}

double TorsoViewCost::torsoCost(const Eigen::Vector2d& torso, double ground) const {
  const std::uint64_t k = key(torso, ground);
  if (!cache_.count(k)) evaluate({k});
  return cache_.at(k);
}

double TorsoViewCost::cost(const Foothold& stance, const Foothold& step, const maps::MapAtTime&) const {
  return torsoCost(torsoOf({stance, step}), (stance.z + step.z) / 2);
}

}  // namespace sensable::planners

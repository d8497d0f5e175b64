#include "engine/maps/range_height_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/core/error.h"
#include "engine/geometry/ground_plane.h"

namespace sensable::maps {
namespace {

constexpr float kNone = std::numeric_limits<float>::quiet_NaN();

}  // namespace

void RangeHeightMap::validate(const GridGeometry& grid, const RangeHeightOptions& options) {
  if (!(grid.resolution > 0) || grid.rows <= 0 || grid.cols <= 0) throw InputError("range height map", "grid", "is empty");
  if (!(options.min_range >= 0) || !(options.max_range > options.min_range))
    throw InputError("range height map", "range", "needs 0 <= min_range < max_range");
  if (options.median_radius < 0 || options.median_radius > 3) throw InputError("range height map", "median_radius", "must be in [0, 3]");
}

RangeHeightMap::RangeHeightMap(const GridGeometry& grid, RangeHeightOptions options) : grid_(grid), options_(options) {
  validate(grid, options);
  highest_.setConstant(grid.rows, grid.cols, kNone);
}

void RangeHeightMap::add(const DepthImage& depth, const geometry::CameraModel& camera, const Eigen::Isometry3d& sensor_to_world) {
  camera.validate("range sensor");
  geometry::validatePose(sensor_to_world, "range sensor");
  if (depth.width != camera.width || depth.height != camera.height)
    throw InputError("range sensor", "depth image", std::to_string(depth.width) + "x" + std::to_string(depth.height) +
                                                        ", the camera is " + std::to_string(camera.width) + "x" +
                                                        std::to_string(camera.height));
  if (depth.depth.size() != std::size_t(depth.width) * std::size_t(depth.height))
    throw InputError("range sensor", "depth image", "holds " + std::to_string(depth.depth.size()) + " values for its size");
  for (int v = 0; v < depth.height; ++v)
    for (int u = 0; u < depth.width; ++u) {
      const float d = depth.at(u, v);
      if (!std::isfinite(d) || d < options_.min_range || d > options_.max_range) continue;
      const Eigen::Vector3d in_camera((u - camera.cx) / camera.fx * d, (v - camera.cy) / camera.fy * d, d);
      const Eigen::Vector3d world = sensor_to_world * in_camera;
      const Cell cell = grid_.cellOf(world.head<2>());
      if (!grid_.inside(cell)) continue;
      float& h = highest_(cell.row, cell.col);
      if (std::isnan(h) || world.z() > h) h = float(world.z());
    }
}

GridMap RangeHeightMap::heights() const {
  GridMap out(grid_.resolution, grid_.origin, grid_.rows, grid_.cols);
  out.add(kHeight, kNone);
  GridMap::Layer& h = out.layer(kHeight);
  const int radius = options_.median_radius;
  std::vector<float> window;
  for (int r = 0; r < grid_.rows; ++r)
    for (int c = 0; c < grid_.cols; ++c) {
      if (std::isnan(highest_(r, c))) continue;  // the filter fills no holes
      window.clear();
      for (int dr = -radius; dr <= radius; ++dr)
        for (int dc = -radius; dc <= radius; ++dc) {
          const int rr = r + dr, cc = c + dc;
          if (rr >= 0 && cc >= 0 && rr < grid_.rows && cc < grid_.cols && !std::isnan(highest_(rr, cc)))
            window.push_back(highest_(rr, cc));
        }
      std::nth_element(window.begin(), window.begin() + std::ptrdiff_t(window.size() / 2), window.end());
      h(r, c) = window[window.size() / 2];
    }
  return out;
}

}  // namespace sensable::maps

#pragma once
// A 2.5D height map from a range sensor (thesis §5.2): each depth pixel (u, v, d)
// becomes a world point through the sensor's intrinsics and pose, and a cell keeps
// the highest point that falls in it, over every frame added as the sensor moves.
// heights() median-filters the result, which removes the single-pixel spikes of
// time-of-flight edges. This is the CPU implementation; it is the reference the GPU
// pass is tested against.
#include <Eigen/Geometry>

#include <vector>

#include "engine/geometry/camera.h"
#include "engine/maps/grid_map.h"

namespace sensable::maps {

// Depth along the optical axis (z), metres, row-major; 0 or non-finite: no return.
struct DepthImage {
  int width = 0, height = 0;
  std::vector<float> depth;
  float at(int u, int v) const { return depth[std::size_t(v) * std::size_t(width) + std::size_t(u)]; }
};

struct RangeHeightOptions {
  double min_range = 0.1, max_range = 5.0;  // returns outside are dropped, metres
  int median_radius = 1;                    // 3 x 3; 0 turns the filter off; at most 3
};

class RangeHeightMap {
 public:
  // Cells never hit have no height (NaN in heights()). Refuses an empty grid and bad
  // options (validate).
  RangeHeightMap(const GridGeometry& grid, RangeHeightOptions options = {});
  static void validate(const GridGeometry& grid, const RangeHeightOptions& options);

  // Adds one frame. `sensor_to_world` maps the camera frame (x right, y down, z
  // forward) into the world (z up). Refuses a depth image of the wrong size, a bad
  // camera and a pose whose rotation is not orthonormal, naming the field.
  void add(const DepthImage& depth, const geometry::CameraModel& camera, const Eigen::Isometry3d& sensor_to_world);

  // The highest point per cell, median-filtered over the cells that have one.
  GridMap heights() const;
  // The same before filtering (NaN where nothing fell).
  const Eigen::MatrixXf& raw() const { return highest_; }

 private:
  GridGeometry grid_;
  RangeHeightOptions options_;
  Eigen::MatrixXf highest_;
};

}  // namespace sensable::maps

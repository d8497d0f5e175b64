#pragma once
// The range-sensor height map (range_height_map.h) as two frame-graph compute passes:
// range_height_scatter projects every depth pixel and keeps each cell's highest
// point with an atomic max, range_height_median filters the cells. Cells accumulate
// across add() calls until reset(). Free of Vulkan headers.
#include <Eigen/Geometry>

#include <memory>

#include "engine/geometry/camera.h"
#include "engine/maps/grid_map.h"
#include "engine/maps/range_height_map.h"

namespace sensable::gpu {
class Context;
}
namespace sensable::graph {
struct FrameTimings;
}

namespace sensable::maps {

class GpuRangeHeightMap {
 public:
  GpuRangeHeightMap(gpu::Context& context, const GridGeometry& grid, const geometry::CameraModel& camera,
                    RangeHeightOptions options = {});
  ~GpuRangeHeightMap();
  GpuRangeHeightMap(const GpuRangeHeightMap&) = delete;
  GpuRangeHeightMap& operator=(const GpuRangeHeightMap&) = delete;

  // One frame; the same refusals as RangeHeightMap::add.
  void add(const DepthImage& depth, const Eigen::Isometry3d& sensor_to_world);
  // The filtered heights after the last add() (NaN where nothing fell).
  GridMap heights() const;
  void reset();  // forget every cell
  const graph::FrameTimings& timings() const;  // of the last add(), per pass

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sensable::maps

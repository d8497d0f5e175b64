#pragma once
// Ground-plane reconstruction (thesis 5.1): a localised camera's undistorted gray frames
// warped onto a top-down floor mosaic through the floor homography, by a frame-graph
// compute pass (floor_warp). Newer views overwrite the cells they cover. Obstacles are
// then segmented from the mosaic (floor_obstacles, and an opening by overhead_morph). The mosaic's
// cell (col, row) is the floor grid's cell: row 0 at the grid origin's y. Free of
// Vulkan headers.
#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <span>

#include "engine/geometry/camera.h"
#include "engine/maps/grid_map.h"
#include "engine/perception/blobs.h"

namespace sensable::gpu {
class Context;
}
namespace sensable::graph {
struct FrameTimings;
}

namespace sensable::perception {

// Obstacles in the mosaic: seen cells whose gray level lies outside the floor's range,
// then opened with a (2 open_radius + 1) square to drop specks.
struct FloorObstacleOptions {
  std::uint8_t floor_low = 0, floor_high = 255;
  int open_radius = 1;  // in [0, 4]
};

class FloorMosaic {
 public:
  // Refuses a floor grid whose column count is not a multiple of 4, a bad camera, an
  // empty floor range and an opening radius outside [0, 4].
  FloorMosaic(gpu::Context& context, const maps::GridGeometry& floor, const geometry::CameraModel& camera,
              FloorObstacleOptions obstacles = {});
  ~FloorMosaic();
  FloorMosaic(const FloorMosaic&) = delete;
  FloorMosaic& operator=(const FloorMosaic&) = delete;

  // One undistorted gray frame (width x height bytes, rows packed) seen from
  // `world_to_camera`. Refuses a wrong size and a non-orthonormal rotation.
  void add(std::span<const std::uint8_t> gray, const Eigen::Isometry3d& world_to_camera);
  MaskView image() const;  // gray, one byte per cell
  MaskView seen() const;   // 255 where some view covered the cell
  MaskView obstacles() const;  // 255 where an obstacle was segmented, after the last add()
  // The floor grid with an occupancy layer (1 obstacle, 0 free or unseen).
  maps::GridMap occupancyMap() const;
  // The 3x3 map from mosaic (col, row, 1) to camera pixels of the last view, as
  // cv::warpPerspective's WARP_INVERSE_MAP takes it (row-major).
  const Eigen::Matrix3d& cellToPixel() const;
  const graph::FrameTimings& timings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sensable::perception

#pragma once
// Ground-plane reconstruction (thesis 5.1): a localised camera's undistorted gray frames
// warped onto a top-down floor mosaic through the floor homography, by a frame-graph
// compute pass (floor_warp). Newer views overwrite the cells they cover. The mosaic's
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

class FloorMosaic {
 public:
  // Refuses a floor grid whose column count is not a multiple of 4 and a bad camera.
  FloorMosaic(gpu::Context& context, const maps::GridGeometry& floor, const geometry::CameraModel& camera);
  ~FloorMosaic();
  FloorMosaic(const FloorMosaic&) = delete;
  FloorMosaic& operator=(const FloorMosaic&) = delete;

  // One undistorted gray frame (width x height bytes, rows packed) seen from
  // `world_to_camera`. Refuses a wrong size and a non-orthonormal rotation.
  void add(std::span<const std::uint8_t> gray, const Eigen::Isometry3d& world_to_camera);
  MaskView image() const;  // gray, one byte per cell
  MaskView seen() const;   // 255 where some view covered the cell
  // The 3x3 map from mosaic (col, row, 1) to camera pixels of the last view, as
  // cv::warpPerspective's WARP_INVERSE_MAP takes it (row-major).
  const Eigen::Matrix3d& cellToPixel() const;
  const graph::FrameTimings& timings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sensable::perception

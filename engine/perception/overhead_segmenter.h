#pragma once
// The overhead camera's GPU front half (thesis 4.2): a UYVY frame is segmented into
// class masks by YUV boxes (all classes in one pass, a bit each), then each mask is
// opened (erode, dilate) and closed (dilate, erode) with square elements, all as
// frame-graph compute passes. The masks come back one byte per pixel for the blob
// search on the CPU. Free of Vulkan headers.
//
// The frame is segmented as the camera gives it; blob measurements are undistorted as
// points afterwards, which moves a centroid exactly where a remapped mask would only
// move its pixels.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "engine/perception/blobs.h"
#include "engine/perception/colour_classes.h"

namespace sensable::gpu {
class Context;
}
namespace sensable::graph {
struct FrameTimings;
}

namespace sensable::perception {

struct SegmenterConfig {
  int width = 0, height = 0;  // width a multiple of 4
  std::vector<ColourClass> classes;
  int open_radius = 1;   // square (2r + 1); 0 skips the opening
  int close_radius = 1;  // 0 skips the closing
};

class OverheadSegmenter {
 public:
  // Refuses sizes (width not a multiple of 4), an empty or oversized class list and
  // radii outside [0, 4], naming the field.
  OverheadSegmenter(gpu::Context& context, SegmenterConfig config);
  ~OverheadSegmenter();
  OverheadSegmenter(const OverheadSegmenter&) = delete;
  OverheadSegmenter& operator=(const OverheadSegmenter&) = delete;

  // One frame: width * height * 2 bytes of UYVY. Returns the masks (bit k: class k),
  // valid until the next call. Refuses a frame of the wrong size.
  MaskView segment(std::span<const std::uint8_t> uyvy);
  const graph::FrameTimings& timings() const;  // per pass, of the last frame
  void setGpuTimestamps(bool enabled);
  const SegmenterConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sensable::perception

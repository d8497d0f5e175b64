#pragma once
// The tracker's image front end as frame-graph compute passes: camera format ->
// gray (and RGBA) -> undistortion -> Gaussian -> Sobel -> non-maximum suppression ->
// hysteresis, producing a binary edge image and the gradient the edge search needs.
// Parameters (sigma, thresholds, region of interest) change per frame without
// recompiling the graph. Free of Vulkan and OpenCV headers.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/geometry/camera.h"
#include "engine/gpu/pass_forms.h"
#include "engine/image/pixel_format.h"

namespace sensable::gpu {
class Context;
}
namespace sensable::graph {
struct FrameTimings;
class FrameGraph;
}

namespace sensable::image {

struct Roi {
  int x = 0, y = 0, width = 0, height = 0;
};

struct CannyParams {
  double sigma = 1.0;  // Gaussian sigma in pixels, (0, FrontendConfig::max_sigma]
  double low = 30.0;   // thresholds on the L1 Sobel magnitude, as cv::Canny(L2gradient=false)
  double high = 90.0;
};

enum FrontendOutput : unsigned {
  kOutputGray = 1u << 0,         // converted frame, before undistortion
  kOutputUndistorted = 1u << 1,  // after undistortion (same as gray without distortion)
  kOutputSmoothed = 1u << 2,
  kOutputGradient = 1u << 3,     // int16 (dx, dy) per pixel; computed only when requested
  kOutputEdges = 1u << 4,        // 0 / 255
  kOutputRgba = 1u << 5,         // converted frame as RGBA8 (not undistorted)
  kOutputClasses = 1u << 6,      // hysteresis input: 0 none, 1 weak, 2 strong (for diagnosis)
};

struct FrontendConfig {
  int width = 0;
  int height = 0;
  PixelFormat format = PixelFormat::Gray8;
  std::optional<geometry::CameraModel> camera;  // undistorts when it has distortion coefficients
  unsigned outputs = kOutputEdges | kOutputGradient;  // which results are read back
  // Upper bound on sweep rounds. Rounds stop once one changes nothing (typically after
  // four or five); each round skipped after that still costs ~50 us on lavapipe.
  int hysteresis_rounds = 10;
  double max_sigma = 4.0;      // fixes the largest kernel (radius 3 sigma)
  std::uint32_t frames_in_flight = 2;
  // How each image pass's lane layout is chosen (form 0: the lanes of a SIMD vector
  // along a row, as GPUs prefer; 1: down a block column, which keeps border tests
  // uniform on CPU implementations). By default it is measured the first time a
  // device meets a frame size and format, and cached beside the pipeline cache
  // (SENSABLE_PASS_FORMS overrides; see gpu/pass_forms.h). Results are the same
  // either way.
  gpu::FormPolicy pass_forms = gpu::FormPolicy::Cached;
  // Adds later passes (the tracker's edge search and fitting) to the front end's graph
  // before it is compiled. They find the results through the graph's blackboard:
  // "gray", "undistorted", "smoothed", "edges", "magnitude_sector" (16-bit L1 Sobel
  // magnitude and NMS sector, as track::packMagnitudeSector) and, with
  // kOutputGradient, "gradient" (int16 pairs); rows of rowStride(width) pixels. Also
  // "edge_bits": the edges as a bit plane, bit x % 32 of word
  // y * edgeWordsPerRow(width) + x / 32 (valid inside the region of interest). The
  // 8-bit "edges" image is made only if something reads it.
  std::function<void(graph::FrameGraph&)> extend;
};

// A read-only view of one result; valid until the next submit() of the same slot.
struct ImageView {
  const std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::size_t stride = 0;       // bytes per row
  int bytes_per_pixel = 1;
  bool empty() const { return data == nullptr; }
  const std::uint8_t* row(int y) const { return data + static_cast<std::size_t>(y) * stride; }
};

struct FrontendFrame {
  ImageView gray, undistorted, smoothed, gradient, edges, rgba, classes;
  Roi roi;  // results are valid inside this rectangle (the whole frame without ROI)
};

class Frontend {
 public:
  Frontend(gpu::Context& context, const FrontendConfig& config);
  ~Frontend();
  Frontend(const Frontend&) = delete;
  Frontend& operator=(const Frontend&) = delete;

  // Validated; throws InputError. Takes effect from the next submitted frame.
  void setCanny(const CannyParams& params);
  const CannyParams& canny() const;
  // Restricts processing to a rectangle (clipped to the frame); nullopt: whole frame.
  void setRoi(std::optional<Roi> roi);

  // Uploads and queues one frame; returns once it is submitted.
  void submit(std::span<const std::uint8_t> frame);
  // Waits for the most recently submitted frame and returns its results.
  FrontendFrame wait();
  // submit() then wait().
  FrontendFrame process(std::span<const std::uint8_t> frame) {
    submit(frame);
    return wait();
  }

  const graph::FrameTimings& timings() const;  // of the last completed frame
  // Per-pass GPU timestamps (the profiler; on by default). See FrameGraph::setGpuTimestamps.
  void setGpuTimestamps(bool enabled);
  std::string graphDot() const;
  // Pixels per row of the 8-bit result images (the width rounded up to 16).
  static int rowStride(int width) { return (width + 15) / 16 * 16; }
  // Words per row of the Canny bit planes (32 pixels a word, padded to four words so
  // the hysteresis sweeps can load four at once).
  static int edgeWordsPerRow(int width) { return ((width + 31) / 32 + 3) / 4 * 4; }
  const FrontendConfig& config() const;
  // Each image pass's lane layout (by pass name) and, where it was measured here or
  // earlier, the median time of both layouts.
  const std::map<std::string, gpu::MeasuredForm>& passForms() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// The Gaussian kernel cv::GaussianBlur uses for 8-bit images (ksize =
// round(6 sigma + 1) | 1) in 8-bit fixed point: the centre weight first, then one
// side; the centre plus twice the sides is exactly 256.
std::vector<std::uint32_t> gaussianHalfKernel(double sigma);

}  // namespace sensable::image

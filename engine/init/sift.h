#pragma once
// SIFT (Lowe 2004) as frame-graph compute passes, the thesis's SiftGPU step (§6.8.1):
// Gaussian scale space with its difference of Gaussians, extrema refined to sub-pixel
// and sub-scale, contrast and edge-response rejection, orientation histograms
// (several orientations per extremum) and 128-D descriptors. Keypoints and
// descriptors are compacted on the GPU through atomic counters and read back once.
// Parameters and conventions are cv::SIFT's (OpenCV 4.6), so results can be compared
// keypoint for keypoint. Free of Vulkan and OpenCV headers.
#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "engine/init/view_matching.h"

namespace sensable::gpu {
class Context;
}
namespace sensable::graph {
struct FrameTimings;
}

namespace sensable::init {

struct SiftOptions {
  int octave_layers = 3;            // scales sampled per octave (Lowe's s)
  double contrast_threshold = 0.04; // on DoG values in [0, 1], divided by octave_layers as cv::SIFT
  double edge_threshold = 10;       // largest principal-curvature ratio kept
  double sigma = 1.6;               // of the first layer of each octave
  bool upsample = true;             // double the image for the first octave (cv::SIFT's default)
  int max_features = 0;             // keep the strongest N by response; 0: all
  int capacity = 32768;             // keypoints the GPU buffers hold; more are counted and dropped
  bool read_pyramid = false;        // keep the Gaussian layers readable (tests, diagnosis)
};

// One keypoint in cv::KeyPoint's conventions: input-image pixels, diameter `size`,
// `angle` in degrees clockwise-positive in image axes as OpenCV reports it.
struct SiftKeypoint {
  float x = 0, y = 0;
  float size = 0;
  float angle = 0;
  float response = 0;  // |DoG| at the refined extremum, in [0, 1] units
  int octave = 0;      // -1 for the upsampled octave
  int layer = 0;       // 1..octave_layers
};

struct SiftFeatures {
  std::vector<SiftKeypoint> keypoints;
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 128, Eigen::RowMajor> descriptors;  // one row per keypoint
  int dropped = 0;  // over the capacity (see SiftOptions::capacity)
  Features toFeatures() const;  // float descriptors for matching
};

class Sift {
 public:
  // For `width` x `height` 8-bit gray images. InputError for options out of range or
  // an image too small to hold one octave.
  Sift(gpu::Context& context, int width, int height, const SiftOptions& options = {});
  ~Sift();
  Sift(const Sift&) = delete;
  Sift& operator=(const Sift&) = delete;

  // Row-major, width * height bytes. InputError for any other size.
  SiftFeatures detect(std::span<const std::uint8_t> gray);

  int octaves() const;
  // Per-pass times of the last detect() (the frame graph's timestamps when enabled).
  const graph::FrameTimings& timings() const;
  void setGpuTimestamps(bool enabled);
  // Gaussian layer `layer` (0..octave_layers + 2) of `octave` (0 is the first, upsampled
  // or not) from the last detect(), with its size. Needs SiftOptions::read_pyramid.
  std::vector<float> gaussianLayer(int octave, int layer, int* width = nullptr, int* height = nullptr) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// cv::GaussianBlur's kernel for float images (ksize = round(8 sigma + 1) | 1), centre
// first, then one side.
std::vector<float> siftGaussianHalfKernel(double sigma);

}  // namespace sensable::init

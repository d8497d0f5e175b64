#pragma once
// Blobs of one class in a mask image (thesis 4.2): connected components (8-connected,
// as cv::connectedComponentsWithStats by default) and their moments. CPU-side: the GPU
// makes the masks, which are one byte per pixel and small to read back, and markers
// cover little of the floor, so labelling runs of pixels (union-find over runs that
// touch the row above, moments summed per run in closed form) costs little more than
// the scan.
#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace sensable::perception {

struct Blob {
  int label = 0;  // 1-based, in order of first pixel in raster order (as OpenCV numbers them)
  int area = 0;   // pixels
  int left = 0, top = 0, width = 0, height = 0;  // bounding box
  Eigen::Vector2d centroid{0, 0};                // pixels
  // The equivalent ellipse of the second central moments: major axis angle
  // (radians, from +x towards +y, in (-pi/2, pi/2]) and semi-axes (pixels).
  double orientation = 0, major = 0, minor = 0;
  double mu20 = 0, mu11 = 0, mu02 = 0;  // central moments, pixels^4 / ... as cv::moments
  // The convex hull of the pixels' squares (pixel centres at integers, so corners at
  // half-integers), counter-clockwise: the outline that covers every pixel, for maps
  // that must keep the feet off all of a marker, not its equivalent ellipse.
  std::vector<Eigen::Vector2d> hull;
};

struct MaskView {
  const std::uint8_t* data = nullptr;
  int width = 0, height = 0;
  std::size_t stride = 0;  // bytes per row
};

// The components of the pixels whose mask byte has any bit of `bits`, with at least
// `min_area` pixels. When `labels` is given it receives the label image (0 for
// background and for components under min_area), row-major width x height.
std::vector<Blob> findBlobs(const MaskView& mask, std::uint8_t bits, int min_area = 1, std::vector<int>* labels = nullptr);

}  // namespace sensable::perception

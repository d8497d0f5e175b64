#pragma once
// The remap table of a camera, built once: for every pixel of the undistorted image,
// where to sample the distorted frame (OpenCV's model, same camera matrix kept).
#include <cstdint>
#include <vector>

#include "engine/geometry/camera.h"

namespace sensable::image {

struct UndistortMap {
  int width = 0;
  int height = 0;
  int frac_bits = 0;               // fixed-point fraction bits of each coordinate
  std::vector<std::uint32_t> table;  // see compute_shaders/undistort.comp for the encoding
  int max_shift = 0;                 // largest |source - destination| in pixels, rounded up
  static constexpr std::uint32_t kOutside = 0xFFFFFFFFu;
};

UndistortMap buildUndistortMap(const geometry::CameraModel& camera);

// Float source coordinates per pixel (x, y interleaved) as cv::initUndistortRectifyMap
// computes them; the reference the table is encoded from.
std::vector<float> undistortCoordinates(const geometry::CameraModel& camera);

}  // namespace sensable::image

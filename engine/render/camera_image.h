#pragma once
// Camera images simulated from pinhole renders: the lens distortion the renderer does
// not apply, and the YUV byte layouts cameras send. Used by the synthetic sequences
// and the simulated overhead camera.
#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "engine/geometry/camera.h"

namespace sensable::render {

// Where each pixel of the distorted image lies in an undistorted (pinhole) render
// that is `margin` pixels larger on every side, so barrel distortion pulls no black in.
struct LensWarp {
  bool active = false;  // false for a camera without distortion: render it directly
  int margin_x = 0, margin_y = 0;
  cv::Mat map_x, map_y;  // CV_32F, size of the output image, in render coordinates

  // Refuses distortion that cannot be inverted over the image.
  explicit LensWarp(const geometry::CameraModel& camera);
  // The pinhole camera to render with: the margins added, no distortion.
  geometry::CameraModel renderCamera(const geometry::CameraModel& camera) const;
};

// BT.601 video-range YUV of an 8-bit BGR image: "uyvy" (4:2:2) or "uyyvyy" (IIDC
// 4:1:1), chroma averaged over each group of pixels.
std::vector<std::uint8_t> toYuv(const cv::Mat& bgr, const std::string& format);

}  // namespace sensable::render

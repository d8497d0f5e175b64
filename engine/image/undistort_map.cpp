#include "engine/image/undistort_map.h"

#include <opencv2/calib3d.hpp>

#include <algorithm>
#include <cmath>

namespace sensable::image {

std::vector<float> undistortCoordinates(const geometry::CameraModel& camera) {
  camera.validate();
  const cv::Matx33d k(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::Mat map_x, map_y;
  cv::initUndistortRectifyMap(k, camera.distortion, cv::noArray(), k, cv::Size(camera.width, camera.height), CV_32FC1,
                              map_x, map_y);
  std::vector<float> xy(static_cast<std::size_t>(camera.width) * camera.height * 2);
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * camera.width + x) * 2;
      xy[i] = map_x.at<float>(y, x);
      xy[i + 1] = map_y.at<float>(y, x);
    }
  return xy;
}

UndistortMap buildUndistortMap(const geometry::CameraModel& camera) {
  const std::vector<float> xy = undistortCoordinates(camera);
  UndistortMap m;
  m.width = camera.width;
  m.height = camera.height;
  // As many fraction bits as fit (OpenCV uses 5) with (size + 2) << bits below 2^16.
  const int extent = std::max(camera.width, camera.height) + 2;
  m.frac_bits = 5;
  while (m.frac_bits > 0 && (extent << m.frac_bits) > 0xFFFF) --m.frac_bits;
  const float scale = static_cast<float>(1 << m.frac_bits);
  m.table.resize(xy.size() / 2);
  double max_shift = 0;
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * camera.width + x;
      const float sx = xy[2 * i], sy = xy[2 * i + 1];
      // Fully outside when no bilinear tap lands in the image (then cv::remap gives the border, 0).
      if (!(sx > -1.0f && sy > -1.0f && sx < static_cast<float>(camera.width) && sy < static_cast<float>(camera.height))) {
        m.table[i] = UndistortMap::kOutside;
        continue;
      }
      const auto fx = static_cast<std::uint32_t>(std::lrint((double(sx) + 1.0) * scale));
      const auto fy = static_cast<std::uint32_t>(std::lrint((double(sy) + 1.0) * scale));
      m.table[i] = (fx & 0xFFFFu) | (fy << 16);
      max_shift = std::max({max_shift, std::abs(double(sx) - x), std::abs(double(sy) - y)});
    }
  m.max_shift = static_cast<int>(std::ceil(max_shift)) + 1;
  return m;
}

}  // namespace sensable::image

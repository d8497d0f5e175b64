#include "engine/render/camera_image.h"

#include <opencv2/calib3d.hpp>

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"

namespace sensable::render {

LensWarp::LensWarp(const geometry::CameraModel& cam) {
  if (!cam.hasDistortion()) return;
  active = true;
  std::vector<cv::Point2f> distorted;
  distorted.reserve(std::size_t(cam.width) * std::size_t(cam.height));
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) distorted.emplace_back(float(x), float(y));
  const cv::Matx33d k(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  std::vector<cv::Point2f> undistorted;
  cv::undistortPoints(distorted, undistorted, k, cam.distortion, cv::noArray(), k);
  float min_x = 0, min_y = 0, max_x = float(cam.width - 1), max_y = float(cam.height - 1);
  for (const auto& p : undistorted) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw InputError("camera", "distortion_coefficients", "cannot be inverted over the image");
    min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x), min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
  }
  margin_x = std::min(cam.width / 2, int(std::ceil(std::max(-min_x, max_x - float(cam.width - 1)))) + 1);
  margin_y = std::min(cam.height / 2, int(std::ceil(std::max(-min_y, max_y - float(cam.height - 1)))) + 1);
  map_x.create(cam.height, cam.width, CV_32F);
  map_y.create(cam.height, cam.width, CV_32F);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const auto& p = undistorted[std::size_t(y) * std::size_t(cam.width) + std::size_t(x)];
      map_x.at<float>(y, x) = p.x + float(margin_x);
      map_y.at<float>(y, x) = p.y + float(margin_y);
    }
}

geometry::CameraModel LensWarp::renderCamera(const geometry::CameraModel& cam) const {
  geometry::CameraModel r = cam;
  r.width += 2 * margin_x;
  r.height += 2 * margin_y;
  r.cx += margin_x;
  r.cy += margin_y;
  r.distortion.clear();
  return r;
}

std::vector<std::uint8_t> toYuv(const cv::Mat& bgr, const std::string& format) {
  std::vector<std::uint8_t> out;
  auto yuv = [](const cv::Vec3b& p, double& y, double& u, double& v) {  // BT.601, video range
    const double b = p[0], g = p[1], r = p[2];
    y = 16 + 0.257 * r + 0.504 * g + 0.098 * b;
    u = 128 - 0.148 * r - 0.291 * g + 0.439 * b;
    v = 128 + 0.439 * r - 0.368 * g - 0.071 * b;
  };
  auto byte = [](double x) { return std::uint8_t(std::clamp(std::lround(x), 0l, 255l)); };
  const int group = format == "uyvy" ? 2 : 4;
  for (int row = 0; row < bgr.rows; ++row)
    for (int col = 0; col < bgr.cols; col += group) {
      double ys[4], us = 0, vs = 0;
      for (int k = 0; k < group; ++k) {
        double u, v;
        yuv(bgr.at<cv::Vec3b>(row, col + k), ys[k], u, v);
        us += u / group, vs += v / group;
      }
      if (group == 2) out.insert(out.end(), {byte(us), byte(ys[0]), byte(vs), byte(ys[1])});
      else out.insert(out.end(), {byte(us), byte(ys[0]), byte(ys[1]), byte(vs), byte(ys[2]), byte(ys[3])});
    }
  return out;
}

}  // namespace sensable::render

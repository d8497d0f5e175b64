#include "bench/overhead_scene.h"

#include <opencv2/imgproc.hpp>

#include <random>

namespace sensable::bench {

OverheadFrame syntheticOverheadFrame(int width, int height, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 4);
  std::uniform_int_distribution<int> px(0, width - 1), py(0, height - 1);
  cv::Mat yuv(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      yuv.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(120 + noise(rng)), cv::saturate_cast<uchar>(128 + noise(rng)),
                                          cv::saturate_cast<uchar>(128 + noise(rng)));
  const cv::Scalar red(80, 100, 200), green(140, 70, 60), blue(60, 200, 110);
  const int scale = std::max(1, width / 320);  // markers grow with the image
  for (int i = 0; i < 6; ++i) cv::circle(yuv, {px(rng), py(rng)}, (6 + i * 2) * scale, i % 2 ? red : green, cv::FILLED);
  for (int i = 0; i < 3; ++i) {
    const cv::RotatedRect bar({float(px(rng)), float(py(rng))}, {float(width) / 6, float(8 * scale)}, float(30 * i + 10));
    cv::Point2f corners[4];
    bar.points(corners);
    cv::fillConvexPoly(yuv, std::vector<cv::Point>(corners, corners + 4), blue);
  }
  for (int i = 0; i < 200 * scale * scale; ++i)
    yuv.at<cv::Vec3b>(py(rng), px(rng)) = i % 3 == 0 ? cv::Vec3b(80, 100, 200) : cv::Vec3b(60, 200, 110);
  OverheadFrame f;
  f.width = width, f.height = height;
  f.uyvy.resize(std::size_t(width) * std::size_t(height) * 2);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x + 1 < width; x += 2) {
      cv::Vec3b& a = yuv.at<cv::Vec3b>(y, x);
      cv::Vec3b& b = yuv.at<cv::Vec3b>(y, x + 1);
      b[1] = a[1], b[2] = a[2];
      std::uint8_t* out = &f.uyvy[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 2];
      out[0] = a[1], out[1] = a[0], out[2] = a[2], out[3] = b[0];
    }
  f.yuv = yuv;
  return f;
}

std::vector<perception::ColourClass> syntheticMarkerClasses() {
  return {{"red", {60, 85, 180}, {100, 115, 220}}, {"green", {120, 55, 45}, {160, 85, 75}}, {"blue", {40, 185, 95}, {80, 215, 125}}};
}

}  // namespace sensable::bench

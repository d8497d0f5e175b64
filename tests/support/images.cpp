#include "tests/support/images.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <stdexcept>

namespace sensable::test {

cv::Mat cubeFrame(int index) {
  char name[64];
  std::snprintf(name, sizeof(name), "image%04d.pgm", index);
  const std::string path = std::string("/usr/share/visp-images-data/ViSP-images/mbt/cube/") + name;
  cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw std::runtime_error("missing test frame " + path + " (apt install visp-images-data)");
  return m;
}

cv::Mat texturedImage(int width, int height, unsigned seed) {
  cv::RNG rng(seed);
  cv::Mat img(height, width, CV_8UC3);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.2);
  for (int i = 0; i < 60; ++i) {
    const cv::Point c(rng.uniform(0, width), rng.uniform(0, height));
    const cv::Scalar colour(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256));
    if (i % 3 == 0) cv::circle(img, c, rng.uniform(5, width / 6), colour, rng.uniform(-1, 4), cv::LINE_AA);
    else if (i % 3 == 1)
      cv::rectangle(img, c, c + cv::Point(rng.uniform(5, width / 5), rng.uniform(5, height / 5)), colour,
                    rng.uniform(-1, 4), cv::LINE_AA);
    else cv::line(img, c, {rng.uniform(0, width), rng.uniform(0, height)}, colour, rng.uniform(1, 4), cv::LINE_AA);
  }
  return img;
}

cv::Mat shapesImage(int width, int height) {
  cv::Mat img(height, width, CV_8UC1, cv::Scalar(40));
  cv::rectangle(img, {width / 8, height / 8}, {width / 2, height / 2}, cv::Scalar(200), cv::FILLED);
  cv::circle(img, {width * 2 / 3, height / 3}, height / 5, cv::Scalar(120), cv::FILLED, cv::LINE_AA);
  cv::ellipse(img, {width / 3, height * 3 / 4}, {width / 5, height / 10}, 30, 0, 360, cv::Scalar(230), 3, cv::LINE_AA);
  for (int i = 0; i < 8; ++i)
    cv::line(img, {width / 2 + i * 12, height / 2}, {width - 10, height - 10 - i * 20}, cv::Scalar(90 + 15 * i), 2,
             cv::LINE_AA);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 0.8);
  return img;
}

cv::Mat toMat(const image::ImageView& view, int type) {
  cv::Mat wrapped(view.height, view.width, type, const_cast<std::uint8_t*>(view.data), view.stride);
  return wrapped.clone();
}

double edgeF1(const cv::Mat& edges, const cv::Mat& reference, int tolerance) {
  const cv::Mat kernel = cv::Mat::ones(2 * tolerance + 1, 2 * tolerance + 1, CV_8U);
  cv::Mat edges_dilated, reference_dilated;
  cv::dilate(edges > 0, edges_dilated, kernel);
  cv::dilate(reference > 0, reference_dilated, kernel);
  const double found = cv::countNonZero(edges), expected = cv::countNonZero(reference);
  if (found == 0 && expected == 0) return 1.0;
  const double precision = found ? cv::countNonZero((edges > 0) & reference_dilated) / found : 0.0;
  const double recall = expected ? cv::countNonZero((reference > 0) & edges_dilated) / expected : 0.0;
  return precision + recall > 0 ? 2 * precision * recall / (precision + recall) : 0.0;
}

}  // namespace sensable::test

// GPU SIFT against cv::SIFT (OpenCV 4.6), pass by pass: the Gaussian pyramid against
// the same chain of cv::resize and cv::GaussianBlur, then keypoints and descriptors
// on the real cube frame, then the refusals.
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "bench/sift_quality.h"
#include "engine/core/error.h"
#include "engine/init/sift.h"
#include "tests/support/gpu_test.h"
#include "tests/support/images.h"

using namespace sensable;

namespace {

std::span<const std::uint8_t> bytesOf(const cv::Mat& gray) { return {gray.data, gray.total()}; }

// cv::SIFT's Gaussian pyramid (createInitialImage and buildGaussianPyramid), rebuilt
// from OpenCV calls.
std::vector<std::vector<cv::Mat>> opencvPyramid(const cv::Mat& gray, int octaves, bool upsample) {
  cv::Mat f, base;
  gray.convertTo(f, CV_32F);
  double given = 0.5;
  if (upsample) {
    cv::resize(f, f, {f.cols * 2, f.rows * 2}, 0, 0, cv::INTER_LINEAR);
    given = 1.0;
  }
  cv::GaussianBlur(f, base, {}, std::sqrt(std::max(1.6 * 1.6 - given * given, 0.01)));
  const double k = std::pow(2.0, 1.0 / 3);
  std::vector<std::vector<cv::Mat>> pyr(static_cast<std::size_t>(octaves));
  for (int o = 0; o < octaves; ++o)
    for (int i = 0; i < 6; ++i) {
      cv::Mat layer;
      if (i == 0) {
        if (o == 0) layer = base;
        else {
          const cv::Mat& below = pyr[std::size_t(o - 1)][3];
          cv::resize(below, layer, {below.cols / 2, below.rows / 2}, 0, 0, cv::INTER_NEAREST);
        }
      } else {
        const double previous = std::pow(k, i - 1) * 1.6, total = previous * k;
        cv::GaussianBlur(pyr[std::size_t(o)][std::size_t(i - 1)], layer, {}, std::sqrt(total * total - previous * previous));
      }
      pyr[std::size_t(o)].push_back(layer);
    }
  return pyr;
}

}  // namespace

GPU_TEST_CASE("the GPU SIFT pyramid equals cv::SIFT's chain of resize and GaussianBlur", "[sift][gpu]") {
  const cv::Mat gray = test::cubeFrame(0)(cv::Rect(100, 80, 320, 240)).clone();
  for (bool upsample : {false, true}) {
    init::SiftOptions options;
    options.upsample = upsample;
    options.read_pyramid = true;
    init::Sift sift(test::context(), gray.cols, gray.rows, options);
    sift.detect(bytesOf(gray));
    const auto reference = opencvPyramid(gray, sift.octaves(), upsample);
    for (int o = 0; o < sift.octaves(); ++o)
      for (int l = 0; l < 6; ++l) {
        int w = 0, h = 0;
        const std::vector<float> ours = sift.gaussianLayer(o, l, &w, &h);
        const cv::Mat& ref = reference[std::size_t(o)][std::size_t(l)];
        REQUIRE(w == ref.cols);
        REQUIRE(h == ref.rows);
        const double diff = cv::norm(cv::Mat(h, w, CV_32F, const_cast<float*>(ours.data())), ref, cv::NORM_INF);
        INFO("upsample " << upsample << ", octave " << o << ", layer " << l);
        CHECK(diff < 1e-3);
      }
  }
}

GPU_TEST_CASE("GPU SIFT finds cv::SIFT's keypoints with the same descriptors on the real cube frame", "[sift][gpu]") {
  const cv::Mat gray = test::cubeFrame(0);
  init::Sift sift(test::context(), gray.cols, gray.rows);
  const init::SiftFeatures ours = sift.detect(bytesOf(gray));
  std::vector<cv::KeyPoint> keys;
  cv::Mat desc;
  cv::SIFT::create()->detectAndCompute(gray, cv::noArray(), keys, desc);
  INFO("ours " << ours.keypoints.size() << ", OpenCV " << keys.size());
  REQUIRE(keys.size() > 100);
  int matched = 0;
  std::vector<double> distances;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const cv::KeyPoint& k = keys[i];
    for (std::size_t j = 0; j < ours.keypoints.size(); ++j) {
      const init::SiftKeypoint& q = ours.keypoints[j];
      const double turn = std::abs(std::remainder(q.angle - k.angle, 360.0));
      if (std::hypot(q.x - k.pt.x, q.y - k.pt.y) < 0.05 && std::abs(q.size / k.size - 1) < 0.01 && turn < 0.5) {
        ++matched;
        double d2 = 0;
        for (int b = 0; b < 128; ++b) d2 += std::pow(double(ours.descriptors(Eigen::Index(j), b)) - desc.at<float>(int(i), b), 2);
        distances.push_back(std::sqrt(d2));
        break;
      }
    }
  }
  std::sort(distances.begin(), distances.end());
  INFO("matched " << matched << "; descriptor distance median " << distances[distances.size() / 2] << ", 95th percentile "
                  << distances[distances.size() * 95 / 100] << ", max " << distances.back());
  CHECK(matched >= int(keys.size() * 95 / 100));
  CHECK(std::abs(int(ours.keypoints.size()) - int(keys.size())) <= int(keys.size() / 20));
  // Measured on the cube: median and 95th percentile 0, the largest 1.41 (two of 128
  // entries a unit apart, rounding); the bounds allow a few such differences.
  CHECK(distances[distances.size() / 2] < 0.5);
  CHECK(distances[distances.size() * 95 / 100] < 1.5);
  CHECK(distances.back() < 4);
}

GPU_TEST_CASE("GPU SIFT repeats and matches at least 0.9 times as well as cv::SIFT on Oxford-style homography pairs", "[sift][gpu]") {
  const cv::Mat klimt = cv::imread("/usr/share/visp-images-data/ViSP-images/Klimt/Klimt.pgm", cv::IMREAD_GRAYSCALE);
  REQUIRE(!klimt.empty());
  for (const bench::PairScores& s : bench::scoreSiftPairs(test::context(), bench::oxfordPairs(klimt))) {
    INFO(s.name << ": repeatability " << s.ours.repeatability << " (OpenCV " << s.opencv.repeatability << "), matching score "
                << s.ours.matching_score << " (OpenCV " << s.opencv.matching_score << "); keypoints " << s.ours_a << " (" << s.opencv_a << ")");
    CHECK(s.opencv.repeatability > 0.2);  // the pairs are hard but not hopeless
    CHECK(s.ours.repeatability >= 0.9 * s.opencv.repeatability);
    CHECK(s.ours.matching_score >= 0.9 * s.opencv.matching_score);
  }
}

GPU_TEST_CASE("GPU SIFT refuses bad sizes and options, and counts the features its buffers cannot hold", "[sift][gpu]") {
  CHECK_THROWS_AS(init::Sift(test::context(), 10, 200), InputError);
  init::SiftOptions bad;
  bad.sigma = 0.3;
  CHECK_THROWS_AS(init::Sift(test::context(), 320, 240, bad), InputError);
  bad = {};
  bad.octave_layers = 0;
  CHECK_THROWS_AS(init::Sift(test::context(), 320, 240, bad), InputError);
  const cv::Mat gray = test::cubeFrame(0);
  init::SiftOptions small;
  small.capacity = 50;
  init::Sift sift(test::context(), gray.cols, gray.rows, small);
  CHECK_THROWS_AS(sift.detect(std::vector<std::uint8_t>(100)), InputError);
  const init::SiftFeatures f = sift.detect(bytesOf(gray));
  CHECK(f.dropped > 0);
  CHECK(f.keypoints.size() <= 100);
  CHECK(f.descriptors.rows() == Eigen::Index(f.keypoints.size()));
  // A blank image has no features at all.
  CHECK(sift.detect(std::vector<std::uint8_t>(gray.total(), 128)).keypoints.empty());
}

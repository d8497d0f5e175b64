// Undistortion against cv::remap, smoothing against cv::GaussianBlur, gradients
// against cv::Sobel and edges against cv::Canny, plus ROI processing.
#include <opencv2/imgproc.hpp>

#include <deque>

#include "engine/image/frontend.h"
#include "engine/image/frontend_impl.h"
#include "engine/image/undistort_map.h"
#include "tests/support/gpu_test.h"
#include "tests/support/images.h"

using namespace sensable;

namespace {

geometry::CameraModel distortedCamera(int w, int h, std::vector<double> distortion) {
  geometry::CameraModel cam;
  cam.width = w;
  cam.height = h;
  cam.fx = 0.9 * w;
  cam.fy = 0.92 * w;
  cam.cx = w / 2.0 - 3.5;
  cam.cy = h / 2.0 + 2.25;
  cam.distortion = std::move(distortion);
  return cam;
}

image::FrontendConfig grayConfig(int w, int h, unsigned outputs) {
  image::FrontendConfig cfg;
  cfg.width = w;
  cfg.height = h;
  cfg.format = image::PixelFormat::Gray8;
  cfg.outputs = outputs;
  cfg.frames_in_flight = 1;
  return cfg;
}

std::span<const std::uint8_t> bytes(const cv::Mat& m) { return {m.data, m.total() * m.elemSize()}; }

// Reference hysteresis on a class map (0 none, 1 weak, 2 strong): flood fill from the
// strong pixels through 8-connected weak ones, inside `rect`.
cv::Mat referenceHysteresis(const cv::Mat& classes, const cv::Rect& rect) {
  cv::Mat out(classes.size(), CV_8U, cv::Scalar(0));
  std::deque<cv::Point> todo;
  for (int y = rect.y; y < rect.br().y; ++y)
    for (int x = rect.x; x < rect.br().x; ++x)
      if (classes.at<uchar>(y, x) == 2) {
        out.at<uchar>(y, x) = 255;
        todo.emplace_back(x, y);
      }
  while (!todo.empty()) {
    const cv::Point p = todo.front();
    todo.pop_front();
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const cv::Point q(p.x + dx, p.y + dy);
        if (!rect.contains(q) || out.at<uchar>(q) || classes.at<uchar>(q) != 1) continue;
        out.at<uchar>(q) = 255;
        todo.push_back(q);
      }
  }
  return out;
}

}  // namespace

GPU_TEST_CASE("undistortion matches cv::remap", "[frontend][undistort]") {
  cv::Mat gray;
  cv::cvtColor(test::texturedImage(640, 480, 21), gray, cv::COLOR_BGR2GRAY);
  for (const auto& coefficients : {std::vector<double>{-0.28, 0.09, 0.0012, -0.0007},
                                   std::vector<double>{-0.31, 0.12, 0.001, 0.0005, -0.02},
                                   std::vector<double>{0.2, -0.1, 0.0, 0.001, 0.01, 0.25, -0.05, 0.02},
                                   std::vector<double>{0.6, 0.4, 0.02, -0.02, 0.3}}) {
    auto cfg = grayConfig(640, 480, image::kOutputUndistorted);
    cfg.camera = distortedCamera(640, 480, coefficients);
    image::Frontend fe(test::context(), cfg);
    const cv::Mat got = test::toMat(fe.process(bytes(gray)).undistorted, CV_8U);
    const std::vector<float> xy = image::undistortCoordinates(*cfg.camera);
    cv::Mat map(480, 640, CV_32FC2, const_cast<float*>(xy.data())), ref;
    cv::remap(gray, ref, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
    const double mean_abs = cv::norm(got, ref, cv::NORM_L1) / static_cast<double>(got.total());
    INFO(coefficients.size() << " coefficients: mean |GPU - cv::remap| = " << mean_abs);
    CHECK(mean_abs <= 1.0);
    // The table rounds like cv::remap and interpolates in its fixed point: bit for bit.
    CHECK(cv::countNonZero(got != ref) == 0);
  }
}

GPU_TEST_CASE("smoothing and gradients match cv::GaussianBlur and cv::Sobel", "[frontend][canny]") {
  cv::Mat textured;
  cv::cvtColor(test::texturedImage(400, 300, 3), textured, cv::COLOR_BGR2GRAY);
  for (const auto& [gray, sigma] : {std::pair{test::cubeFrame(0), 0.8}, std::pair{test::cubeFrame(0), 1.0},
                                    std::pair{test::cubeFrame(0), 1.5}, std::pair{test::cubeFrame(0), 2.5},
                                    std::pair{textured, 1.0}, std::pair{textured, 3.7}}) {
    image::Frontend fe(test::context(), grayConfig(gray.cols, gray.rows, image::kOutputSmoothed | image::kOutputGradient));
    fe.setCanny({sigma, 20, 60});
    const auto out = fe.process(bytes(gray));
    const cv::Mat smoothed = test::toMat(out.smoothed, CV_8U);
    cv::Mat ref;
    cv::GaussianBlur(gray, ref, cv::Size(0, 0), sigma);
    INFO("sigma " << sigma);
    CHECK(cv::norm(smoothed, ref, cv::NORM_INF) <= 1);
    // The integer kernel arithmetic is OpenCV's 8-bit one: bit for bit on these inputs.
    CHECK(cv::countNonZero(smoothed != ref) == 0);
    // Gradients on the GPU's own smoothed image must equal OpenCV's Sobel exactly.
    cv::Mat dx, dy;
    cv::Sobel(smoothed, dx, CV_16S, 1, 0, 3, 1, 0, cv::BORDER_REPLICATE);
    cv::Sobel(smoothed, dy, CV_16S, 0, 1, 3, 1, 0, cv::BORDER_REPLICATE);
    const cv::Mat grad = test::toMat(out.gradient, CV_16SC2);
    cv::Mat channels[2];
    cv::split(grad, channels);
    CHECK(cv::norm(channels[0], dx, cv::NORM_INF) == 0);
    CHECK(cv::norm(channels[1], dy, cv::NORM_INF) == 0);
  }
}

GPU_TEST_CASE("edges match cv::Canny on the same smoothed input", "[frontend][canny]") {
  cv::Mat textured;
  cv::cvtColor(test::texturedImage(640, 480, 5), textured, cv::COLOR_BGR2GRAY);
  const std::vector<std::pair<std::string, cv::Mat>> images = {
      {"cube frame 0", test::cubeFrame(0)}, {"cube frame 150", test::cubeFrame(150)},
      {"textured", textured}, {"shapes", test::shapesImage(512, 384)},
      {"narrow shapes (width not a multiple of 32)", test::shapesImage(322, 150)}};
  for (const auto& [name, gray] : images) {
    for (const image::CannyParams params : {image::CannyParams{1.0, 20, 60}, image::CannyParams{1.4, 40, 100}}) {
      auto cfg = grayConfig(gray.cols, gray.rows, image::kOutputSmoothed | image::kOutputEdges | image::kOutputClasses);
      image::Frontend fe(test::context(), cfg);
      fe.setCanny(params);
      const auto out = fe.process(bytes(gray));
      const cv::Mat smoothed = test::toMat(out.smoothed, CV_8U);
      const cv::Mat edges = test::toMat(out.edges, CV_8U);
      cv::Mat ref;
      cv::Canny(smoothed, ref, params.low, params.high, 3, false);
      const double f1 = test::edgeF1(edges, ref, 1);
      const double exact = 1.0 - cv::countNonZero(edges != ref) / static_cast<double>(edges.total());
      INFO(name << " sigma " << params.sigma << ": F1 " << f1 << ", pixel agreement " << exact << ", "
                << cv::countNonZero(ref) << " reference edge pixels");
      CHECK(cv::countNonZero(ref) > 1000);
      CHECK(f1 >= 0.95);
      // Sobel, the sector rules and hysteresis follow cv::Canny exactly: the maps are identical.
      CHECK(cv::countNonZero(edges != ref) == 0);
      // Hysteresis converged: identical to a flood fill over the GPU's own class map.
      const cv::Mat classes = test::toMat(out.classes, CV_8U);
      CHECK(cv::countNonZero(edges != referenceHysteresis(classes, {0, 0, gray.cols, gray.rows})) == 0);
    }
  }
}

GPU_TEST_CASE("ROI processing equals full-frame processing inside the ROI", "[frontend][roi]") {
  cv::Mat gray;
  cv::cvtColor(test::texturedImage(640, 480, 9), gray, cv::COLOR_BGR2GRAY);
  auto cfg = grayConfig(640, 480, image::kOutputUndistorted | image::kOutputSmoothed | image::kOutputGradient |
                                      image::kOutputClasses | image::kOutputEdges);
  cfg.camera = distortedCamera(640, 480, {-0.25, 0.07, 0.001, 0.0});
  image::Frontend fe(test::context(), cfg);
  const auto full = fe.process(bytes(gray));
  const cv::Mat full_und = test::toMat(full.undistorted, CV_8U), full_smooth = test::toMat(full.smoothed, CV_8U);
  const cv::Mat full_grad = test::toMat(full.gradient, CV_16SC2), full_classes = test::toMat(full.classes, CV_8U);
  const cv::Mat full_edges = test::toMat(full.edges, CV_8U);
  CHECK(full.roi.width == 640);

  for (const image::Roi roi : {image::Roi{101, 57, 203, 161}, image::Roi{0, 300, 90, 180}, image::Roi{500, 0, 140, 77}}) {
    fe.setRoi(roi);
    const auto part = fe.process(bytes(gray));
    const cv::Rect r(part.roi.x, part.roi.y, part.roi.width, part.roi.height);
    INFO("roi " << r);
    CHECK(r.contains({roi.x, roi.y}));
    CHECK(r.contains({roi.x + roi.width - 1, roi.y + roi.height - 1}));
    CHECK(cv::norm(test::toMat(part.undistorted, CV_8U)(r), full_und(r), cv::NORM_INF) == 0);
    CHECK(cv::norm(test::toMat(part.smoothed, CV_8U)(r), full_smooth(r), cv::NORM_INF) == 0);
    CHECK(cv::norm(test::toMat(part.gradient, CV_16SC2)(r), full_grad(r), cv::NORM_INF) == 0);
    CHECK(cv::norm(test::toMat(part.classes, CV_8U)(r), full_classes(r), cv::NORM_INF) == 0);
    // Hysteresis connects only inside the ROI: exactly the flood fill restricted to it.
    const cv::Mat roi_edges = test::toMat(part.edges, CV_8U)(r);
    CHECK(cv::norm(roi_edges, referenceHysteresis(full_classes, r)(r), cv::NORM_INF) == 0);
    CHECK(cv::countNonZero(roi_edges & ~full_edges(r)) == 0);
  }
}

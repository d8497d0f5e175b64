// YUV / RGB conversion against cv::cvtColor (the same fixed-point arithmetic, so the
// results must be identical; the acceptance asks for +-1), or a textbook BT.601
// reference where OpenCV has no conversion (IIDC 4:1:1).
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "engine/image/frontend.h"
#include "tests/support/gpu_test.h"
#include "tests/support/images.h"

using namespace sensable;
using image::PixelFormat;

namespace {

constexpr int kW = 320, kH = 240;

struct Converted {
  cv::Mat gray, rgba;
};

Converted convert(PixelFormat format, const std::vector<std::uint8_t>& frame, int w = kW, int h = kH) {
  image::FrontendConfig cfg;
  cfg.width = w;
  cfg.height = h;
  cfg.format = format;
  cfg.outputs = image::kOutputGray | image::kOutputRgba;
  cfg.frames_in_flight = 1;
  image::Frontend fe(test::context(), cfg);
  const auto out = fe.process(frame);
  return {test::toMat(out.gray, CV_8UC1), test::toMat(out.rgba, CV_8UC4)};
}

std::vector<std::uint8_t> bytesOf(const cv::Mat& m) { return std::vector<std::uint8_t>(m.datastart, m.dataend); }

double maxDiff(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_INF); }

// Random Y, U, V bytes laid out as a packed 4:2:2 frame.
std::vector<std::uint8_t> randomBytes(std::size_t n, unsigned seed) {
  cv::Mat m(1, static_cast<int>(n), CV_8U);
  cv::RNG(seed).fill(m, cv::RNG::UNIFORM, 0, 256);
  return bytesOf(m);
}

// BT.601 video range, in floating point.
cv::Vec3b textbookRgb(int y, int u, int v) {
  const double c = 1.164 * std::max(0, y - 16);
  auto sat = [](double x) { return static_cast<uchar>(std::clamp(std::lround(x), 0l, 255l)); };
  return {sat(c + 1.596 * (v - 128)), sat(c - 0.813 * (v - 128) - 0.391 * (u - 128)), sat(c + 2.018 * (u - 128))};
}

}  // namespace

GPU_TEST_CASE("I420 and NV12 convert like cv::cvtColor", "[frontend][yuv]") {
  const cv::Mat bgr = test::texturedImage(kW, kH);
  cv::Mat i420;
  cv::cvtColor(bgr, i420, cv::COLOR_BGR2YUV_I420);
  cv::Mat ref_rgb, ref_gray;
  cv::cvtColor(i420, ref_rgb, cv::COLOR_YUV2RGBA_I420);
  cv::cvtColor(i420, ref_gray, cv::COLOR_YUV2GRAY_I420);
  const auto got = convert(PixelFormat::I420, bytesOf(i420));
  CHECK(maxDiff(got.gray, ref_gray) == 0);
  CHECK(maxDiff(got.rgba, ref_rgb) == 0);

  // NV12: the same planes with U and V interleaved.
  std::vector<std::uint8_t> nv12 = bytesOf(i420);
  const std::size_t y_size = kW * kH, c_size = y_size / 4;
  for (std::size_t i = 0; i < c_size; ++i) {
    nv12[y_size + 2 * i] = i420.data[y_size + i];
    nv12[y_size + 2 * i + 1] = i420.data[y_size + c_size + i];
  }
  cv::Mat nv12_mat(kH * 3 / 2, kW, CV_8U, nv12.data());
  cv::cvtColor(nv12_mat, ref_rgb, cv::COLOR_YUV2RGBA_NV12);
  const auto got_nv12 = convert(PixelFormat::NV12, nv12);
  CHECK(maxDiff(got_nv12.gray, ref_gray) == 0);
  CHECK(maxDiff(got_nv12.rgba, ref_rgb) == 0);
}

GPU_TEST_CASE("packed 4:2:2 (UYVY, YUYV) converts like cv::cvtColor", "[frontend][yuv]") {
  const auto frame = randomBytes(kW * kH * 2, 3);
  cv::Mat packed(kH, kW, CV_8UC2, const_cast<std::uint8_t*>(frame.data()));
  for (auto [format, to_rgb, to_gray] : {std::tuple{PixelFormat::UYVY, cv::COLOR_YUV2RGBA_UYVY, cv::COLOR_YUV2GRAY_UYVY},
                                          std::tuple{PixelFormat::YUYV, cv::COLOR_YUV2RGBA_YUYV, cv::COLOR_YUV2GRAY_YUYV}}) {
    cv::Mat ref_rgb, ref_gray;
    cv::cvtColor(packed, ref_rgb, to_rgb);
    cv::cvtColor(packed, ref_gray, to_gray);
    const auto got = convert(format, frame);
    INFO(image::formatName(format));
    CHECK(maxDiff(got.gray, ref_gray) == 0);
    CHECK(maxDiff(got.rgba, ref_rgb) == 0);
  }
}

GPU_TEST_CASE("IIDC 4:1:1 (UYYVYY) matches the BT.601 reference", "[frontend][yuv]") {
  const auto frame = randomBytes(kW * kH * 3 / 2, 5);
  const auto got = convert(PixelFormat::UYYVYY, frame);
  int worst_rgb = 0, worst_gray = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; x += 4) {
      const std::uint8_t* g = &frame[(static_cast<std::size_t>(y) * kW + x) * 3 / 2];
      const int u = g[0], v = g[3];
      const int luma[4] = {g[1], g[2], g[4], g[5]};
      for (int i = 0; i < 4; ++i) {
        const cv::Vec3b ref = textbookRgb(luma[i], u, v);
        const cv::Vec4b px = got.rgba.at<cv::Vec4b>(y, x + i);
        for (int c = 0; c < 3; ++c) worst_rgb = std::max(worst_rgb, std::abs(int(px[c]) - int(ref[c])));
        worst_gray = std::max(worst_gray, std::abs(int(got.gray.at<uchar>(y, x + i)) - luma[i]));
      }
    }
  CHECK(worst_rgb <= 1);
  CHECK(worst_gray == 0);
}

GPU_TEST_CASE("RGB, BGR and gray input convert like cv::cvtColor", "[frontend][yuv]") {
  const cv::Mat bgr = test::texturedImage(kW, kH, 11);
  cv::Mat rgb, ref_gray, ref_rgba;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  cv::cvtColor(bgr, ref_gray, cv::COLOR_BGR2GRAY);
  cv::cvtColor(bgr, ref_rgba, cv::COLOR_BGR2RGBA);
  const auto from_rgb = convert(PixelFormat::RGB8, bytesOf(rgb));
  const auto from_bgr = convert(PixelFormat::BGR8, bytesOf(bgr));
  CHECK(maxDiff(from_rgb.gray, ref_gray) == 0);
  CHECK(maxDiff(from_bgr.gray, ref_gray) == 0);
  CHECK(maxDiff(from_rgb.rgba, ref_rgba) == 0);
  CHECK(maxDiff(from_bgr.rgba, ref_rgba) == 0);
  const auto from_gray = convert(PixelFormat::Gray8, bytesOf(ref_gray));
  CHECK(maxDiff(from_gray.gray, ref_gray) == 0);
}

GPU_TEST_CASE("widths that are not a multiple of four convert correctly", "[frontend][yuv]") {
  const cv::Mat bgr = test::texturedImage(322, 50, 13);
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  const auto got = convert(PixelFormat::BGR8, bytesOf(bgr), 322, 50);
  CHECK(maxDiff(got.gray, gray) == 0);
}

GPU_TEST_CASE("a luma plane with padded-row layout is used in place as the gray image", "[frontend][yuv]") {
  const cv::Mat bgr = test::texturedImage(kW, kH, 17);
  cv::Mat i420, gray;
  cv::cvtColor(bgr, i420, cv::COLOR_BGR2YUV_I420);
  cv::cvtColor(i420, gray, cv::COLOR_YUV2GRAY_I420);
  image::FrontendConfig cfg;
  cfg.width = kW;
  cfg.height = kH;
  cfg.format = PixelFormat::I420;
  cfg.outputs = image::kOutputGray | image::kOutputEdges;  // no RGBA: no conversion pass
  cfg.frames_in_flight = 1;
  image::Frontend fe(test::context(), cfg);
  const auto out = fe.process(bytesOf(i420));
  CHECK(fe.graphDot().find("yuv_convert") == std::string::npos);
  CHECK(maxDiff(test::toMat(out.gray, CV_8UC1), gray) == 0);
}

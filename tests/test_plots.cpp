// The benchmark's PNG charts show what they claim: a rising series rises, shaded
// frames are shaded, and bars are as long as their values.
#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>

#include "tests/support/files.h"
#include "tools/plots.h"

using namespace sensable;

namespace {

// Pixels of `img` within `tolerance` of the colour (BGR) in each channel.
std::vector<cv::Point> pixelsNear(const cv::Mat& img, cv::Vec3b bgr, int tolerance) {
  std::vector<cv::Point> out;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (std::abs(p[0] - bgr[0]) <= tolerance && std::abs(p[1] - bgr[1]) <= tolerance && std::abs(p[2] - bgr[2]) <= tolerance)
        out.push_back({x, y});
    }
  return out;
}

}  // namespace

TEST_CASE("line plots are PNGs whose series and shading sit where the data says", "[bench][plots]") {
  tools::PlotPanel panel{"ramp", "mm", {{"rising", {}, {230, 20, 20}}}, std::vector<bool>(100, false)};
  for (int f = 0; f < 100; ++f) panel.series[0].values.push_back(f);
  for (int f = 40; f < 60; ++f) panel.shaded[std::size_t(f)] = true;
  const std::string path = test::tempDir() + "/ramp.png";
  tools::writeLinePlot(path, "a ramp", {panel});
  const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  REQUIRE(!img.empty());
  const auto red = pixelsNear(img, {20, 20, 230}, 60);  // anti-aliased edges vary
  REQUIRE(red.size() > 200);
  // Left quarter of the red line lower in the image (larger y) than the right quarter.
  int min_x = img.cols, max_x = 0;
  for (const auto& p : red) min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
  double left_y = 0, right_y = 0;
  int left = 0, right = 0;
  for (const auto& p : red) {
    if (p.x < min_x + (max_x - min_x) / 4) left_y += p.y, ++left;
    if (p.x > max_x - (max_x - min_x) / 4) right_y += p.y, ++right;
  }
  REQUIRE(left > 0);
  REQUIRE(right > 0);
  CHECK(left_y / left > right_y / right + 100);  // the panel is 200 px high
  // The shade lies in the middle fifth of the frames only.
  const auto shade = pixelsNear(img, {225, 225, 255}, 3);  // BGR of the light red shade
  int in_middle = 0, outside = 0;
  for (const auto& p : shade) {
    const double fraction = double(p.x - min_x) / double(max_x - min_x);
    (fraction > 0.38 && fraction < 0.62 ? in_middle : outside)++;
  }
  CHECK(in_middle > 1000);
  CHECK(outside < in_middle / 20);
}

TEST_CASE("bar charts draw bars as long as their values", "[bench][plots]") {
  const std::string path = test::tempDir() + "/bars.png";
  tools::writeBarChart(path, "two bars", "ms", {{"short", 1.0}, {"long", 2.0}});
  const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  REQUIRE(!img.empty());
  // Each bar's length: the bar colour's extent along its row.
  std::vector<int> lengths;
  for (int y = 0; y < img.rows; ++y) {
    int count = 0;
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      count += p == cv::Vec3b(180, 120, 40);
    }
    if (count > 0 && (lengths.empty() || std::abs(count - lengths.back()) > 5)) lengths.push_back(count);
  }
  REQUIRE(lengths.size() == 2);
  CHECK(double(lengths[1]) / lengths[0] == Approx(2).epsilon(0.02));
  CHECK_THROWS_WITH(tools::writeBarChart("/nonexistent/dir/bars.png", "x", "ms", {{"a", 1}}), Catch::Contains("cannot be written"));
}

// The overhead camera's segmentation (GPU) and blobs (CPU) against OpenCV: cv::inRange
// on the frame's (Y, U, V), cv::morphologyEx opening then closing, and
// cv::connectedComponentsWithStats with cv::moments.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "bench/overhead_scene.h"
#include "engine/core/error.h"
#include "engine/graph/frame_graph.h"
#include "engine/perception/blobs.h"
#include "engine/perception/overhead_segmenter.h"
#include "support/gpu_test.h"

using namespace sensable;
using namespace sensable::perception;

namespace {

using Frame = bench::OverheadFrame;
Frame syntheticFrame(int width, int height, unsigned seed) { return bench::syntheticOverheadFrame(width, height, seed); }
std::vector<ColourClass> markerClasses() { return bench::syntheticMarkerClasses(); }

cv::Mat referenceMask(const Frame& f, const ColourClass& c, int open, int close) {
  cv::Mat mask;
  cv::inRange(f.yuv, cv::Scalar(c.low[0], c.low[1], c.low[2]), cv::Scalar(c.high[0], c.high[1], c.high[2]), mask);
  if (open > 0) cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, {2 * open + 1, 2 * open + 1}));
  if (close > 0)
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, {2 * close + 1, 2 * close + 1}));
  return mask;
}

}  // namespace

GPU_TEST_CASE("GPU colour segmentation and morphology equal inRange and morphologyEx", "[overhead][gpu]") {
  const auto [open, close] = GENERATE(std::pair{0, 0}, std::pair{1, 1}, std::pair{2, 1}, std::pair{4, 3});
  INFO("open " << open << ", close " << close);
  const Frame f = syntheticFrame(320, 240, 4);
  SegmenterConfig config{320, 240, markerClasses(), open, close};
  OverheadSegmenter segmenter(test::context(), config);
  const MaskView masks = segmenter.segment(f.uyvy);
  for (std::size_t k = 0; k < config.classes.size(); ++k) {
    const cv::Mat expected = referenceMask(f, config.classes[k], open, close);
    int differ = 0, set = 0;
    for (int y = 0; y < f.height; ++y)
      for (int x = 0; x < f.width; ++x) {
        const bool ours = masks.data[std::size_t(y) * masks.stride + std::size_t(x)] & (1u << k);
        differ += ours != (expected.at<uchar>(y, x) != 0);
        set += ours;
      }
    INFO("class " << config.classes[k].name);
    CHECK(differ == 0);
    CHECK((set > 300 || open > 2));  // a 9 x 9 opening removes the 8-pixel bars: nothing to compare then but zeros
  }
  CHECK(segmenter.timings().passes.size() == std::size_t(1 + (open ? 2 : 0) + (close ? 2 : 0)));
}

TEST_CASE("blobs equal connectedComponentsWithStats up to renumbering, moments within 0.5 %", "[overhead]") {
  const Frame f = syntheticFrame(320, 240, 8);
  const ColourClass red = markerClasses()[0], blue = markerClasses()[2];
  cv::Mat mask = referenceMask(f, red, 1, 1) | referenceMask(f, blue, 1, 1);
  const MaskView view{mask.data, mask.cols, mask.rows, mask.step};
  std::vector<int> labels;
  const std::vector<Blob> blobs = findBlobs(view, 0xFF, 1, &labels);
  cv::Mat cv_labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(mask, cv_labels, stats, centroids, 8, CV_32S);
  REQUIRE(int(blobs.size()) == count - 1);
  REQUIRE(blobs.size() >= 5);
  // Labels correspond one to one.
  std::map<int, int> ours_to_cv;
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      const int ours = labels[std::size_t(y) * std::size_t(mask.cols) + std::size_t(x)], theirs = cv_labels.at<int>(y, x);
      REQUIRE((ours == 0) == (theirs == 0));
      if (!ours) continue;
      const auto [it, fresh] = ours_to_cv.try_emplace(ours, theirs);
      REQUIRE(it->second == theirs);
    }
  for (const Blob& b : blobs) {
    const int l = ours_to_cv.at(b.label);
    CHECK(b.area == stats.at<int>(l, cv::CC_STAT_AREA));
    CHECK(b.left == stats.at<int>(l, cv::CC_STAT_LEFT));
    CHECK(b.top == stats.at<int>(l, cv::CC_STAT_TOP));
    CHECK(b.width == stats.at<int>(l, cv::CC_STAT_WIDTH));
    CHECK(b.height == stats.at<int>(l, cv::CC_STAT_HEIGHT));
    CHECK(b.centroid.x() == Approx(centroids.at<double>(l, 0)).epsilon(1e-9));
    CHECK(b.centroid.y() == Approx(centroids.at<double>(l, 1)).epsilon(1e-9));
    const cv::Moments m = cv::moments(cv_labels == l, true);
    CHECK(b.mu20 == Approx(m.mu20).epsilon(0.005));
    CHECK(b.mu11 == Approx(m.mu11).margin(0.005 * std::max(m.mu20, m.mu02)));
    CHECK(b.mu02 == Approx(m.mu02).epsilon(0.005));
    const double cv_angle = 0.5 * std::atan2(2 * m.mu11, m.mu20 - m.mu02);
    CHECK(b.orientation == Approx(cv_angle).margin(1e-6));
  }
}

TEST_CASE("a bar's blob gives its orientation and axes", "[overhead]") {
  cv::Mat mask = cv::Mat::zeros(200, 200, CV_8U);
  const cv::RotatedRect bar({100, 100}, {120, 10}, 25);
  cv::Point2f c[4];
  bar.points(c);
  cv::fillConvexPoly(mask, std::vector<cv::Point>(c, c + 4), 255);
  const std::vector<Blob> blobs = findBlobs({mask.data, mask.cols, mask.rows, mask.step}, 0xFF);
  REQUIRE(blobs.size() == 1);
  CHECK(blobs[0].orientation == Approx(25 * M_PI / 180).margin(0.01));
  // A uniform rectangle's equivalent ellipse has semi-axes of side / sqrt(3).
  CHECK(blobs[0].major == Approx(120 / std::sqrt(3.0)).epsilon(0.03));
  CHECK(blobs[0].minor == Approx(10 / std::sqrt(3.0)).epsilon(0.15));
}

GPU_TEST_CASE("the segmenter refuses bad sizes, classes and frames by name", "[overhead][gpu]") {
  CHECK_THROWS_WITH(OverheadSegmenter(test::context(), {322, 240, markerClasses()}), Catch::Contains("multiple of 4"));
  CHECK_THROWS_WITH(OverheadSegmenter(test::context(), {320, 240, {}}), Catch::Contains("classes"));
  OverheadSegmenter segmenter(test::context(), {320, 240, markerClasses()});
  const std::vector<std::uint8_t> short_frame(320 * 240);
  CHECK_THROWS_WITH(segmenter.segment(short_frame), Catch::Contains("320x240 UYVY"));
}

TEST_CASE("colour class files round-trip and bad ones are refused by field", "[overhead]") {
  const std::string dir = std::filesystem::temp_directory_path() / "sensable_colour_classes";
  std::filesystem::create_directories(dir);
  const std::string good = dir + "/good.yaml";
  saveColourClasses(good, markerClasses());
  const std::vector<ColourClass> loaded = loadColourClasses(good);
  REQUIRE(loaded.size() == 3);
  CHECK(loaded[2].name == "blue");
  CHECK(loaded[2].low == markerClasses()[2].low);
  CHECK(loaded[2].high == markerClasses()[2].high);
  auto refused = [&](const std::string& text, const std::string& field) {
    const std::string path = dir + "/bad.yaml";
    std::ofstream(path) << text;
    CHECK_THROWS_WITH(loadColourClasses(path), Catch::Contains(field));
  };
  refused("classes: {}\n", "classes");
  refused("classes: {red: {y: [0, 10], u: [0, 10]}}\n", "classes.red");
  refused("classes: {red: {y: [20, 10], u: [0, 10], v: [0, 10]}}\n", "classes.red.y");
  refused("classes: {red: {y: [0, 300], u: [0, 10], v: [0, 10]}}\n", "classes.red.y");
  refused("classes: {red: {y: [0, 10], u: [0, 10], v: [0, 10], w: [1, 2]}}\n", "classes.red.w");
  std::string nine = "classes:\n";
  for (int i = 0; i < 9; ++i) nine += "  c" + std::to_string(i) + ": {y: [0, 1], u: [0, 1], v: [0, 1]}\n";
  refused(nine, "more than 8");
}

TEST_CASE("a colour class sampled from example pixels holds them and little else", "[overhead]") {
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0, 3);
  std::vector<std::array<std::uint8_t, 3>> samples;
  for (int i = 0; i < 500; ++i)
    samples.push_back({cv::saturate_cast<uchar>(80 + n(rng)), cv::saturate_cast<uchar>(100 + n(rng)), cv::saturate_cast<uchar>(200 + n(rng))});
  const ColourClass c = sampleColourClass("red", samples);
  for (const auto& s : samples) CHECK(c.contains(s[0], s[1], s[2]));
  CHECK_FALSE(c.contains(120, 128, 128));  // the floor
  CHECK(c.high[0] - c.low[0] < 40);
  CHECK_THROWS_WITH(sampleColourClass("none", {}), Catch::Contains("samples"));
}

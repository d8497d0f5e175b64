// The overhead camera's segmentation (GPU) and blobs (CPU) against OpenCV: cv::inRange
// on the frame's (Y, U, V), cv::morphologyEx opening then closing, and
// cv::connectedComponentsWithStats with cv::moments.
#include <opencv2/core.hpp>
#include <opencv2/calib3d.hpp>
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
#include "engine/geometry/projection.h"
#include "engine/maps/planar.h"
#include "engine/maps/timed_map.h"
#include "engine/perception/overhead_localiser.h"
#include "engine/perception/overhead_perception.h"
#include "engine/perception/overhead_segmenter.h"
#include "support/gpu_test.h"
#include "tools/calibrate_colours.h"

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
    // The hull is OpenCV's hull of the component's pixel squares.
    std::vector<cv::Point2f> corners, cv_hull;
    for (int y = 0; y < mask.rows; ++y)
      for (int x = 0; x < mask.cols; ++x)
        if (cv_labels.at<int>(y, x) == l)
          for (const float dx : {-0.5f, 0.5f})
            for (const float dy : {-0.5f, 0.5f}) corners.emplace_back(float(x) + dx, float(y) + dy);
    cv::convexHull(corners, cv_hull);
    CHECK(std::abs(maps::signedArea(b.hull)) == Approx(cv::contourArea(cv_hull)).epsilon(1e-9));
    CHECK(maps::signedArea(b.hull) > 0);
    for (const cv::Point2f& c : corners) CHECK(cv::pointPolygonTest(cv_hull, c, false) >= 0);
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

namespace {

// An overhead camera 3 m above the floor looking straight down, with barrel distortion.
geometry::CameraModel overheadCamera() {
  geometry::CameraModel c;
  c.width = 640, c.height = 480, c.fx = c.fy = 520, c.cx = 319.5, c.cy = 239.5;
  c.distortion = {-0.12, 0.03, 0.0005, -0.0003};
  return c;
}
Eigen::Isometry3d overheadPose() {  // world -> camera
  Eigen::Isometry3d camera_to_world = Eigen::Isometry3d::Identity();
  camera_to_world.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // x along world x, y against world y, looking down
  camera_to_world.translation() = Eigen::Vector3d(2.0, 1.5, 3.0);
  return camera_to_world.inverse();
}

// Sets `bit` on every pixel a filled world region (points every 2 mm) projects to.
template <class Inside>
void paint(std::vector<std::uint8_t>& mask, const geometry::CameraModel& cam, const Eigen::Isometry3d& pose, const Eigen::Vector2d& lo,
           const Eigen::Vector2d& hi, double z, int bit, Inside inside) {
  for (double x = lo.x(); x <= hi.x(); x += 0.002)
    for (double y = lo.y(); y <= hi.y(); y += 0.002) {
      if (!inside(Eigen::Vector2d(x, y))) continue;
      const Eigen::Vector2d p = geometry::project(cam, pose, {x, y, z});
      const int u = int(std::lround(p.x())), v = int(std::lround(p.y()));
      if (u >= 0 && v >= 0 && u < cam.width && v < cam.height) mask[std::size_t(v) * std::size_t(cam.width) + std::size_t(u)] |= std::uint8_t(1 << bit);
    }
}

}  // namespace

TEST_CASE("undistortPixel inverts the lens model as cv::undistortPoints does", "[overhead]") {
  const geometry::CameraModel cam = overheadCamera();
  const cv::Matx33d k(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  std::vector<cv::Point2f> pixels{{10, 10}, {320, 240}, {600, 50}, {100, 470}, {630, 470}}, expected;
  cv::undistortPoints(pixels, expected, k, cam.distortion, cv::noArray(), k,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const Eigen::Vector2d ours = geometry::undistortPixel(cam, {pixels[i].x, pixels[i].y});
    CHECK(ours.x() == Approx(expected[i].x).margin(0.01));
    CHECK(ours.y() == Approx(expected[i].y).margin(0.01));
    // And distorting it again gives the pixel back.
    const Eigen::Vector2d n((ours.x() - cam.cx) / cam.fx, (ours.y() - cam.cy) / cam.fy);
    const Eigen::Vector2d back = geometry::distortNormalized(cam, n);
    CHECK(back.x() * cam.fx + cam.cx == Approx(pixels[i].x).margin(1e-6));
  }
}

TEST_CASE("the overhead localiser finds the robot, the goal and obstacles within 2 cm", "[overhead]") {
  const geometry::CameraModel cam = overheadCamera();
  const Eigen::Isometry3d pose = overheadPose();
  OverheadLocaliserConfig config;
  config.camera = cam, config.world_to_camera = pose;
  config.robot_front = 0, config.robot_back = 1, config.goal = 2, config.obstacles = {3};
  config.marker_height = 1.0;
  const maps::Pose2 robot{1.2, 1.1, 0.5};
  const Eigen::Vector2d goal(3.1, 2.3);
  const maps::Pose2 bar{2.6, 0.8, -0.4}, block{1.2, 2.2, 0.3}, hidden{1.25, 1.05, 0.0};  // the last under the robot
  std::vector<std::uint8_t> mask(std::size_t(cam.width) * cam.height, 0);
  const Eigen::Vector2d heading(std::cos(robot.yaw), std::sin(robot.yaw));
  for (const auto& [offset, bit] : {std::pair{0.12, 0}, std::pair{-0.12, 1}}) {
    const Eigen::Vector2d c = robot.position() + offset * heading;
    paint(mask, cam, pose, c.array() - 0.05, c.array() + 0.05, config.marker_height, bit,
          [&](const Eigen::Vector2d& p) { return (p - c).norm() <= 0.05; });
  }
  paint(mask, cam, pose, goal.array() - 0.08, goal.array() + 0.08, 0, 2, [&](const Eigen::Vector2d& p) { return (p - goal).norm() <= 0.08; });
  for (const auto& [o, half_length] : {std::pair{bar, 0.25}, std::pair{block, 0.08}, std::pair{hidden, 0.08}}) {
    const maps::Polygon outline = maps::transformed(maps::rectangle(half_length, 0.04), o);
    const Eigen::AlignedBox2d box = maps::bounds(outline);
    paint(mask, cam, pose, box.min(), box.max(), 0, 3, [&](const Eigen::Vector2d& p) { return maps::contains(outline, p); });
  }
  // Only half the hidden block shows, seen round the body: it is reported, and the
  // hidden floor tells the tracker it is cut off.
  OverheadLocaliser localiser(config);
  const OverheadObservation seen = localiser.update(0.0, {mask.data(), cam.width, cam.height, std::size_t(cam.width)});
  REQUIRE(seen.robot);
  // Measured: 0.3 mm, 0.02 degrees, 1.3 mm; the bounds are a few times that.
  CHECK((seen.robot->position() - robot.position()).norm() < 0.002);
  CHECK(std::abs(maps::wrapAngle(seen.robot->yaw - robot.yaw)) < 0.003);
  REQUIRE(seen.goal);
  CHECK((*seen.goal - goal).norm() < 0.005);
  REQUIRE(seen.obstacles.size() == 3);
  for (const maps::ObstacleDetection& d : seen.obstacles) {
    const maps::Polygon placed = maps::transformed(d.outline, {d.position.x(), d.position.y(), d.orientation});
    if ((d.position - hidden.position()).norm() < 0.2) {
      CHECK(maps::intersects(placed, localiser.body()));
      continue;
    }
    CHECK_FALSE(maps::intersects(placed, localiser.body()));
    const maps::Pose2& truth = (d.position - bar.position()).norm() < 0.2 ? bar : block;
    INFO("obstacle near " << truth.x << ", " << truth.y);
    CHECK((d.position - truth.position()).norm() < 0.003);  // measured 0.3 and 0.5 mm
    // Orientation modulo a half turn (a bar's blob has no front); measured 0.17 and 0.48 degrees.
    CHECK(std::abs(std::remainder(d.orientation - truth.yaw, M_PI)) < 0.025);
  }
  // The outline covers the marker it came from, to a pixel (about 7 mm here).
  const maps::ObstacleDetection bar_seen = *std::find_if(seen.obstacles.begin(), seen.obstacles.end(),
                                                         [&](auto& d) { return (d.position - bar.position()).norm() < 0.2; });
  const maps::Polygon bar_outline = maps::transformed(bar_seen.outline, {bar_seen.position.x(), bar_seen.position.y(), bar_seen.orientation});
  for (const Eigen::Vector2d& corner : maps::transformed(maps::rectangle(0.25, 0.04), bar)) {
    double nearest = 1e9;
    for (const Eigen::Vector2d& p : bar_outline) nearest = std::min(nearest, (p - corner).norm());
    CHECK(nearest < 0.015);
  }
  const maps::ObstacleDetection long_one =
      std::max_element(seen.obstacles.begin(), seen.obstacles.end(), [](auto& a, auto& b) { return a.half_length < b.half_length; })[0];
  CHECK(long_one.half_length == Approx(0.25).epsilon(0.1));
  CHECK(long_one.half_width == Approx(0.04).epsilon(0.25));
  // The hidden floor: the footprint and, beyond it, the shadow of the body's top as
  // seen from the camera 3 m up.
  const maps::Polygon& hidden_floor = localiser.body();
  CHECK(maps::contains(hidden_floor, robot.position()));
  const Eigen::Vector2d camera(2.0, 1.5);
  const maps::Polygon footprint = maps::transformed(maps::rectangle(config.body_half_length, config.body_half_width), *seen.robot);
  const Eigen::Vector2d far_corner =
      *std::max_element(footprint.begin(), footprint.end(), [&](auto& a, auto& b) { return (a - camera).norm() < (b - camera).norm(); });
  const double lift = 3.0 / (3.0 - config.body_height);
  CHECK(maps::contains(hidden_floor, camera + 0.98 * lift * (far_corner - camera)));
  CHECK_FALSE(maps::contains(hidden_floor, camera + 1.03 * lift * (far_corner - camera)));
}

TEST_CASE("calibrate-colours samples classes from rectangles of a UYVY frame", "[overhead][cli]") {
  // 64 x 32: the left half a red marker, the right half the floor, both noisy.
  const int width = 64, height = 32;
  std::mt19937 rng(6);
  std::normal_distribution<double> n(0, 3);
  std::vector<std::uint8_t> uyvy(std::size_t(width) * height * 2);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; x += 2) {
      const bool marker = x < width / 2;
      std::uint8_t* p = &uyvy[(std::size_t(y) * width + x) * 2];
      p[0] = cv::saturate_cast<uchar>((marker ? 100 : 128) + n(rng));  // U
      p[1] = cv::saturate_cast<uchar>((marker ? 80 : 120) + n(rng));   // Y0
      p[2] = cv::saturate_cast<uchar>((marker ? 200 : 128) + n(rng));  // V
      p[3] = cv::saturate_cast<uchar>((marker ? 80 : 120) + n(rng));   // Y1
    }
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "sensable_calibrate_colours";
  std::filesystem::create_directories(dir);
  const std::string frame = (dir / "frame.uyvy").string(), out = (dir / "classes.yaml").string();
  std::ofstream(frame, std::ios::binary).write(reinterpret_cast<const char*>(uyvy.data()), std::streamsize(uyvy.size()));
  tools::CalibrateColoursOptions options;
  options.frame = frame, options.size = "64x32", options.out = out;
  options.classes = {"red=2,2,28,28", "floor=34,2,28,28"};
  REQUIRE(tools::runCalibrateColours(options) == 0);
  const std::vector<ColourClass> classes = loadColourClasses(out);
  REQUIRE(classes.size() == 2);
  CHECK(classes[0].name == "red");
  CHECK(classes[0].contains(80, 100, 200));
  CHECK_FALSE(classes[0].contains(120, 128, 128));
  CHECK(classes[1].contains(120, 128, 128));
  options.classes = {"red=50,2,28,28"};
  CHECK_THROWS_WITH(tools::runCalibrateColours(options), Catch::Contains("inside the 64x32 frame"));
  options.classes = {"red:2,2,4,4"};
  CHECK_THROWS_WITH(tools::runCalibrateColours(options), Catch::Contains("NAME=X,Y,W,H"));
  options.classes = {"red=2,2,4,4"}, options.size = "64x31";
  CHECK_THROWS_WITH(tools::runCalibrateColours(options), Catch::Contains("bytes"));
}

namespace {

// Paints a world region's colour into a UYVY frame: Y at each pixel it covers, and the
// pair's chroma.
template <class Inside>
void paintColour(std::vector<std::uint8_t>& uyvy, const geometry::CameraModel& cam, const Eigen::Isometry3d& pose,
                 const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double z, const std::array<std::uint8_t, 3>& yuv,
                 Inside inside) {
  for (double x = lo.x(); x <= hi.x(); x += 0.002)
    for (double y = lo.y(); y <= hi.y(); y += 0.002) {
      if (!inside(Eigen::Vector2d(x, y))) continue;
      const Eigen::Vector2d p = geometry::project(cam, pose, {x, y, z});
      const int u = int(std::lround(p.x())), v = int(std::lround(p.y()));
      if (u < 0 || v < 0 || u >= cam.width || v >= cam.height) continue;
      std::uint8_t* pair = &uyvy[(std::size_t(v) * std::size_t(cam.width) + std::size_t(u & ~1)) * 2];
      pair[0] = yuv[1], pair[2] = yuv[2], pair[u & 1 ? 3 : 1] = yuv[0];
    }
}

}  // namespace

GPU_TEST_CASE("overhead perception end to end: a spinning blade's map from 25 fps frames", "[overhead][gpu]") {
  const geometry::CameraModel cam = overheadCamera();
  const Eigen::Isometry3d pose = overheadPose();
  OverheadPerceptionConfig config;
  config.segmenter = {cam.width, cam.height, markerClasses(), 1, 1};
  config.segmenter.classes.push_back({"yellow", {150, 25, 135}, {190, 55, 165}});
  config.localiser.camera = cam, config.localiser.world_to_camera = pose;
  config.localiser.robot_front = 0, config.localiser.robot_back = 1, config.localiser.goal = 2, config.localiser.obstacles = {3};
  OverheadPerception perception(test::context(), config);
  const maps::Pose2 robot{1.0, 1.0, 0.3};
  const Eigen::Vector2d hub(2.6, 1.8);
  const double rate = 1.2;  // rad/s
  std::mt19937 rng(12);
  std::normal_distribution<double> noise(0, 2);
  double t = 0;
  OverheadObservation seen;
  for (int frame = 0; frame <= 30; ++frame) {
    t = frame / 25.0;
    std::vector<std::uint8_t> uyvy(std::size_t(cam.width) * cam.height * 2);
    for (std::size_t i = 0; i < uyvy.size(); ++i) uyvy[i] = cv::saturate_cast<uchar>((i % 2 ? 120 : 128) + noise(rng));
    const Eigen::Vector2d heading(std::cos(robot.yaw), std::sin(robot.yaw));
    for (const auto& [offset, colour] : {std::pair{0.12, std::array<std::uint8_t, 3>{80, 100, 200}},
                                         std::pair{-0.12, std::array<std::uint8_t, 3>{140, 70, 60}}}) {
      const Eigen::Vector2d c = robot.position() + offset * heading;
      paintColour(uyvy, cam, pose, c.array() - 0.05, c.array() + 0.05, 1.0, colour, [&](const Eigen::Vector2d& p) { return (p - c).norm() <= 0.05; });
    }
    const maps::Polygon blade = maps::transformed(maps::rectangle(0.35, 0.03), {hub.x(), hub.y(), rate * t});
    const Eigen::AlignedBox2d box = maps::bounds(blade);
    paintColour(uyvy, cam, pose, box.min(), box.max(), 0, {170, 40, 150}, [&](const Eigen::Vector2d& p) { return maps::contains(blade, p); });
    seen = perception.update(t, uyvy);
  }
  REQUIRE(seen.robot);
  CHECK((seen.robot->position() - robot.position()).norm() < 0.002);  // measured 0.2 mm
  const std::vector<maps::Obstacle> obstacles = perception.localiser().tracker().obstacles();
  REQUIRE(obstacles.size() == 1);
  CHECK(obstacles[0].angular_velocity == Approx(rate).epsilon(0.02));
  CHECK((obstacles[0].poseAt(t).position() - hub).norm() < 0.003);  // measured 0.4 mm
  // The planner's map half a second ahead: the blade's tip where it will be, not where it was.
  maps::GridMap terrain = maps::GridMap::covering({0, 0}, {4, 3}, 0.02);
  terrain.add(maps::kHeight, 0.0f);
  const maps::TimedMap map = perception.map(std::move(terrain));
  const double later = t + 0.5;
  const Eigen::Vector2d tip_then = hub + 0.3 * Eigen::Vector2d(std::cos(rate * later), std::sin(rate * later));
  const Eigen::Vector2d tip_now = hub + 0.3 * Eigen::Vector2d(std::cos(rate * t), std::sin(rate * t));
  CHECK(map.at(later).heightAt(tip_then) > 0);
  CHECK(map.at(later).heightAt(tip_now) == 0);
  // Class indices the segmenter has no class for are refused.
  OverheadPerceptionConfig bad = config;
  bad.localiser.obstacles = {5};
  CHECK_THROWS_WITH(OverheadPerception(test::context(), bad), Catch::Contains("class index"));
}

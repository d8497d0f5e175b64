// Trajectories and synthetic sequences: every trajectory type, the files a sequence
// writes, ground truth that agrees with the pixels through lens distortion, and
// refusal without leftovers.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <fstream>

#include "engine/core/error.h"
#include "engine/geometry/camera.h"
#include "engine/geometry/projection.h"
#include "engine/render/scene.h"
#include "engine/render/sequence.h"
#include "engine/render/trajectory.h"
#include "tests/support/files.h"
#include "tests/support/gpu_test.h"

using namespace sensable;
using Catch::Contains;
namespace fs = std::filesystem;

namespace {

std::string freshDir(const std::string& name) {
  const std::string dir = test::tempDir() + "/" + name;
  fs::remove_all(dir);
  return dir;
}

std::vector<std::vector<std::string>> readCsv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace

TEST_CASE("every trajectory type keeps the target in view", "[sequences]") {
  const std::string keys = test::writeFile("keys.txt", "# t x y z qw qx qy qz\n0 -2 0 1 0.5 -0.5 0.5 -0.5\n2 -2 1 1 0.5 -0.5 0.5 -0.5\n");
  const geometry::CameraModel camera{640, 480, 500, 500, 319.5, 239.5, {}};
  for (const std::string& type : std::vector<std::string>{"semicircle", "tripod", "walking", "handheld", "keyframes:" + keys}) {
    INFO(type);
    render::TrajectoryOptions o;
    o.type = type;
    o.fps = 10;
    o.target = Eigen::Vector3d(0.45, 0, 0.2);
    const auto samples = render::makeTrajectory(o);
    const std::size_t expected = type == "semicircle" ? 230 : type == "walking" ? 120 : type == "tripod" || type == "handheld" ? 100 : 21;
    CHECK(samples.size() == expected);
    for (std::size_t i = 0; i < samples.size(); i += 7) {
      const Eigen::Vector3d in_camera = samples[i].world_T_cam.inverse() * o.target;
      REQUIRE(in_camera.z() > 0.5);
      const Eigen::Vector2d px = geometry::projectToPixel(camera, in_camera);
      if (type.rfind("keyframes", 0) == 0) continue;  // these look where the file says
      CHECK(std::abs(px.x() - 319.5) < 40);  // shake and sway move it a little off centre
      CHECK(std::abs(px.y() - 239.5) < 40);
    }
  }
  render::TrajectoryOptions bad;
  bad.type = "orbit";
  CHECK_THROWS_WITH(render::makeTrajectory(bad), Contains("unknown trajectory 'orbit'"));
  bad.type = "keyframes:" + test::writeFile("bad_keys.txt", "0 0 0 0 1 0 0 0\n1 0 0\n");
  CHECK_THROWS_WITH(render::makeTrajectory(bad), Contains("bad_keys.txt:2:") && Contains("t x y z qw qx qy qz"));
}

GPU_TEST_CASE("a sequence writes frames, calibration and ground truth for each trajectory", "[sequences]") {
  const render::Scene scene = render::loadScene(std::string(SENSABLE_SCENES_DIR) + "/stairs_white.json");
  render::SequenceOptions options;
  options.camera = {80, 60, 75, 75, 39.5, 29.5, {}};
  for (const std::string& type : std::vector<std::string>{"semicircle", "tripod", "walking", "handheld"}) {
    INFO(type);
    render::TrajectoryOptions t;
    t.type = type;
    t.fps = 2;
    t.duration = 1.5;
    t.target = render::sceneTarget(scene);
    const auto samples = render::makeTrajectory(t);
    options.format = type == "walking" ? "uyvy" : (type == "handheld" ? "uyyvyy" : "png");
    const std::string dir = freshDir("seq_" + type);
    const auto report = render::writeSequence(test::context(), scene, samples, options, dir);
    CHECK(report.frames == 3);
    CHECK(fs::exists(dir + "/frames/000002." + options.format));
    if (options.format == "uyvy") CHECK(fs::file_size(dir + "/frames/000000.uyvy") == 80 * 60 * 2);
    if (options.format == "uyyvyy") CHECK(fs::file_size(dir + "/frames/000000.uyyvyy") == 80 * 60 * 3 / 2);
    const auto gt = readCsv(dir + "/ground_truth.csv");
    REQUIRE(gt.size() == 1 + 3);  // the floor is not tracked
    CHECK(gt[1][2] == "stairs");
    const geometry::CameraModel cam = geometry::loadCamera(dir + "/camera.yaml");
    CHECK(cam.fx == 75);
    CHECK(cam.width == 80);
    CHECK(fs::exists(dir + "/sequence.json"));
    CHECK_FALSE(fs::exists(dir + ".partial"));
  }
}

GPU_TEST_CASE("ground truth and lens distortion agree with the rendered pixels", "[sequences]") {
  // A small bright square facing a tripod camera; its blob's centroid must be where
  // the ground-truth pose and the distorted camera put the square's centre.
  const std::string scene_file = test::writeFile("marker.json", R"({"objects": [
    {"name": "marker", "shape": {"type": "box", "size": [0.02, 0.04, 0.04]}, "pose": {"translation": [0.25, 0.3, 0.9]},
     "material": {"colour": [1, 1, 1]}},
    {"name": "anchor", "tracked": false, "shape": {"type": "box", "size": [0.01, 0.01, 0.01]}, "pose": {"translation": [0, 0, 1]},
     "material": {"colour": [0, 0, 0]}}]})");
  const render::Scene scene = render::loadScene(scene_file);
  render::TrajectoryOptions t;
  t.type = "tripod";
  t.duration = 0.1;
  t.fps = 10;
  t.target = Eigen::Vector3d(0, 0, 1);
  render::SequenceOptions options;
  options.camera = {320, 240, 300, 300, 159.5, 119.5, {-0.35, 0.12, 0.001, -0.002}};
  const std::string dir = freshDir("seq_marker");
  render::writeSequence(test::context(), scene, render::makeTrajectory(t), options, dir);
  const cv::Mat frame = cv::imread(dir + "/frames/000000.png", cv::IMREAD_GRAYSCALE);
  REQUIRE_FALSE(frame.empty());
  cv::Mat mask;
  cv::threshold(frame, mask, 60, 255, cv::THRESH_BINARY);
  const cv::Moments m = cv::moments(mask, true);
  REQUIRE(m.m00 > 20);
  const auto gt = readCsv(dir + "/ground_truth.csv");
  REQUIRE(gt.size() == 2);
  Eigen::Isometry3d cam_T_marker = Eigen::Isometry3d::Identity();
  cam_T_marker.translation() = Eigen::Vector3d(std::stod(gt[1][3]), std::stod(gt[1][4]), std::stod(gt[1][5]));
  cam_T_marker.linear() = Eigen::Quaterniond(std::stod(gt[1][9]), std::stod(gt[1][6]), std::stod(gt[1][7]), std::stod(gt[1][8])).toRotationMatrix();
  // The face towards the camera is the box's -x face; its centre is at (-0.01, 0, 0.02).
  const Eigen::Vector2d expected = geometry::project(options.camera, cam_T_marker, Eigen::Vector3d(-0.01, 0, 0.02));
  INFO("blob at " << m.m10 / m.m00 << ", " << m.m01 / m.m00 << "; ground truth projects to " << expected.transpose());
  CHECK(std::abs(m.m10 / m.m00 - expected.x()) < 0.5);
  CHECK(std::abs(m.m01 / m.m00 - expected.y()) < 0.5);
}

GPU_TEST_CASE("sequences refuse bad options and leave nothing behind", "[sequences][inputs]") {
  const render::Scene scene = render::loadScene(std::string(SENSABLE_SCENES_DIR) + "/tea_carton.json");
  render::TrajectoryOptions t;
  t.type = "tripod";
  t.duration = 0.1;
  t.target = render::sceneTarget(scene);
  const auto samples = render::makeTrajectory(t);
  render::SequenceOptions options;
  options.camera = {64, 48, 60, 60, 31.5, 23.5, {}};
  const std::string dir = freshDir("seq_refused");
  options.format = "jpeg";
  CHECK_THROWS_WITH(render::writeSequence(test::context(), scene, samples, options, dir), Contains("unknown frame format 'jpeg'"));
  options.format = "uyyvyy";
  options.camera.width = 66;
  CHECK_THROWS_WITH(render::writeSequence(test::context(), scene, samples, options, dir), Contains("multiple of 4"));
  options.format = "png";
  options.camera.width = 64;
  fs::create_directories(dir);
  CHECK_THROWS_WITH(render::writeSequence(test::context(), scene, samples, options, dir), Contains("exists already"));
  CHECK(fs::is_empty(dir));
  CHECK_FALSE(fs::exists(dir + ".partial"));
}

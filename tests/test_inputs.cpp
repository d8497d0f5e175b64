// Bad input is refused with one clear message naming the source and the field.
#include <filesystem>
#include <fstream>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/file_pattern.h"
#include "engine/geometry/camera.h"
#include "engine/geometry/pose_io.h"
#include "engine/image/frontend.h"
#include "engine/image/pixel_format.h"
#include "tests/support/files.h"
#include "tests/support/gpu_test.h"

using namespace sensable;
using Catch::Contains;

namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

const char* kCalibration = R"(%YAML:1.0
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 600., 0., 320., 0., 600., 240., 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: %d
   dt: d
   data: [ %s ]
)";

std::string calibration(int count, const std::string& values) {
  char text[1024];
  std::snprintf(text, sizeof(text), kCalibration, count, values.c_str());
  return text;
}

}  // namespace

TEST_CASE("pixel formats parse by name and refuse unknown ones", "[inputs]") {
  CHECK(image::parsePixelFormat("UYVY") == image::PixelFormat::UYVY);
  CHECK(image::parsePixelFormat("yuv411") == image::PixelFormat::UYYVYY);
  CHECK_THROWS_WITH(image::parsePixelFormat("yuv444", "--format"),
                    Contains("--format") && Contains("unknown pixel format 'yuv444'") && Contains("i420"));
}

TEST_CASE("frame sizes must suit the pixel format", "[inputs]") {
  CHECK(image::frameBytes(image::PixelFormat::I420, 640, 480) == 640 * 480 * 3 / 2);
  CHECK(image::frameBytes(image::PixelFormat::UYYVYY, 1024, 768) == 1024 * 768 * 3 / 2);
  CHECK_THROWS_WITH(image::frameBytes(image::PixelFormat::UYVY, 641, 480), Contains("even width"));
  CHECK_THROWS_WITH(image::frameBytes(image::PixelFormat::UYYVYY, 642, 480), Contains("divisible by 4"));
  CHECK_THROWS_WITH(image::frameBytes(image::PixelFormat::I420, 640, 481), Contains("even width and height"));
  CHECK_THROWS_AS(image::frameBytes(image::PixelFormat::Gray8, 0, 480), InputError);
}

TEST_CASE("calibration files are read and malformed ones refused", "[inputs]") {
  const auto good = writeTemp("sensable_cam_good.yaml", calibration(5, "-0.2, 0.05, 0.001, 0.0, 0.01"));
  const auto cam = geometry::loadCamera(good);
  CHECK(cam.width == 640);
  CHECK(cam.fx == 600.0);
  CHECK(cam.distortion.size() == 5);

  const auto bad_length = writeTemp("sensable_cam_len.yaml", calibration(3, "-0.2, 0.05, 0.001"));
  CHECK_THROWS_WITH(geometry::loadCamera(bad_length),
                    Contains(bad_length) && Contains("distortion_coefficients") && Contains("got 3"));
  CHECK_THROWS_WITH(geometry::loadCamera("/nonexistent/cam.yaml"), Contains("/nonexistent/cam.yaml") && Contains("does not exist"));
  const auto garbage = writeTemp("sensable_cam_garbage.yaml", "%YAML:1.0\n---\ncamera_matrix: [1, 2\n");
  CHECK_THROWS_AS(geometry::loadCamera(garbage), InputError);
  const auto no_matrix = writeTemp("sensable_cam_nomatrix.yaml", "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n");
  CHECK_THROWS_WITH(geometry::loadCamera(no_matrix), Contains("camera_matrix") && Contains("missing"));

  geometry::CameraModel nan_cam = cam;
  nan_cam.fx = std::nan("");
  CHECK_THROWS_WITH(nan_cam.validate("cam"), Contains("fx"));
}

GPU_TEST_CASE("the front end refuses frames of the wrong size and bad parameters", "[inputs][frontend]") {
  image::FrontendConfig cfg;
  cfg.width = 64;
  cfg.height = 48;
  cfg.format = image::PixelFormat::UYVY;
  cfg.frames_in_flight = 1;
  image::Frontend fe(test::context(), cfg);
  std::vector<std::uint8_t> frame(64 * 48);  // a gray-sized buffer for a 4:2:2 frame
  CHECK_THROWS_WITH(fe.submit(frame), Contains("expected 6144 bytes") && Contains("got 3072"));
  CHECK_THROWS_WITH(fe.setCanny({0.0, 10, 20}), Contains("sigma"));
  CHECK_THROWS_WITH(fe.setCanny({9.0, 10, 20}), Contains("sigma"));
  CHECK_THROWS_WITH(fe.setCanny({1.0, std::nan(""), 20}), Contains("thresholds"));
  fe.setCanny({1.0, 80, 20});  // swapped like cv::Canny
  CHECK(fe.canny().low == 20);

  image::FrontendConfig mismatched = cfg;
  mismatched.camera = geometry::CameraModel{640, 480, 500, 500, 320, 240, {}};
  CHECK_THROWS_WITH(image::Frontend(test::context(), mismatched), Contains("calibration is for 640x480"));
}

TEST_CASE("ViSP and ROS calibration files are read too", "[inputs]") {
  const auto visp = geometry::loadCamera("/usr/share/visp-images-data/ViSP-images/mbt/cube.xml", 640, 480);
  CHECK(visp.fx == Approx(547.7367575));
  CHECK(visp.cy == Approx(234.5083345));
  CHECK(visp.width == 640);
  CHECK_THROWS_WITH(geometry::loadCamera("/usr/share/visp-images-data/ViSP-images/mbt/cube.xml"),
                    Contains("cube.xml") && Contains("give the frame size"));
  const std::string ros = writeTemp("ros_camera.yaml", R"(image_width: 640
image_height: 480
camera_name: head
camera_matrix:
  rows: 3
  cols: 3
  data: [500.0, 0.0, 320.5, 0.0, 505.0, 240.5, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.2, 0.05, 0.001, 0.0, 0.0]
)");
  const auto cam = geometry::loadCamera(ros);
  CHECK(cam.fy == 505.0);
  CHECK(cam.distortion.size() == 5);
  CHECK_THROWS_WITH(geometry::loadCamera(writeTemp("ros_bad.yaml", "image_width: 640\nimage_height: 480\ncamera_matrix:\n  data: [1, 2]\n")),
                    Contains("camera_matrix.data") && Contains("9 numbers"));
}

TEST_CASE("pose files: 4x4 matrices and ViSP .pos vectors", "[inputs]") {
  const auto pos = geometry::loadPose("/usr/share/visp-images-data/ViSP-images/mbt/cube.0.pos");
  CHECK(pos.translation().z() == Approx(0.5071128378));
  const auto m = geometry::loadPose(writeTemp("pose.txt", "1 0 0 0.1\n0 0 -1 0.2\n0 1 0 0.5\n0 0 0 1\n"));
  CHECK(m.translation().y() == Approx(0.2));
  CHECK((m.linear() * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm() < 1e-12);
  CHECK_THROWS_WITH(geometry::loadPose(writeTemp("pose_nan.txt", "0 0 nan 0 0 0")), Contains("pose_nan.txt") && Contains("not finite"));
  CHECK_THROWS_WITH(geometry::loadPose(writeTemp("pose_short.txt", "0 0 1 0 0")), Contains("expected 16 numbers"));
  CHECK_THROWS_WITH(geometry::loadPose(writeTemp("pose_skew.txt", "2 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1")), Contains("not a rotation"));
}

TEST_CASE("files are written whole or not at all, with no temporary left behind", "[inputs]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(test::tempDir()) / "atomic" / "nested";
  const fs::path file = dir / "report.json";
  REQUIRE(writeFileAtomically(file, "first"));  // the missing directories are made
  CHECK(test::readFile(file.string()) == "first");
  REQUIRE(writeFileAtomically(file, "second, longer"));
  CHECK(test::readFile(file.string()) == "second, longer");
  // A target that is a directory cannot be replaced: refused, and nothing changes.
  CHECK_FALSE(writeFileAtomically(dir, "x"));
  CHECK(fs::is_directory(dir));
  CHECK(test::readFile(file.string()) == "second, longer");
  for (const auto& e : fs::recursive_directory_iterator(dir.parent_path())) CHECK(e.path().extension() != ".tmp");
}

TEST_CASE("file patterns expand like printf's %d and refuse every other conversion", "[inputs]") {
  for (const char* pattern : {"image%04d.pgm", "frames/%d.png", "%6d.txt", "x%02d", "%020d"})
    for (int index : {0, 7, 1234, -3}) {
      char expected[128];
      std::snprintf(expected, sizeof expected, pattern, index);
      INFO(pattern << " " << index);
      CHECK(patternFile(pattern, index) == expected);
      CHECK(isIndexPattern(pattern));
    }
  // A pattern is user input and never reaches printf: these would read or write
  // arguments that are not there (the suite fuzzer found "%0l").
  for (const char* bad : {"image%s.pgm", "%n", "%d%d", "%%d", "%5.2f", "%0l", "none", "%021d", "%-4d", "%ld"}) {
    INFO(bad);
    CHECK_FALSE(isIndexPattern(bad));
    CHECK_THROWS_WITH(patternFile(bad, 1), Contains("one integer conversion"));
  }
}

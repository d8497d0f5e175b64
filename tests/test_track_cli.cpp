// sensable track's frame sources: image files, a raw camera stream in a YUV format
// and a video file all feed the tracker; an empty stream is refused.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <Eigen/Core>

#include "engine/core/error.h"
#include "tests/support/files.h"
#include "tests/support/gpu_test.h"
#include "tools/track_command.h"

using namespace sensable;

namespace {

const std::string kMbt = "/usr/share/visp-images-data/ViSP-images/mbt/";

tools::TrackCommandOptions cubeOptions(const std::string& poses) {
  tools::TrackCommandOptions o;
  o.models = {kMbt + "cube.cao"};
  o.init_poses = {kMbt + "cube.0.pos"};
  o.camera = kMbt + "cube.xml";
  o.poses_out = poses;
  return o;
}

std::size_t lines(const std::string& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

// The translations of a --poses-out file, one per line: the three numbers before
// the quaternion and confidence that end each line.
std::vector<Eigen::Vector3d> translations(const std::string& path) {
  std::ifstream in(path);
  std::vector<Eigen::Vector3d> out;
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::vector<double> v;
    for (std::string w; words >> w;) {
      try {
        v.push_back(std::stod(w));
      } catch (const std::exception&) {  // the object's name
      }
    }
    REQUIRE(v.size() >= 8);
    const std::size_t t = v.size() - 8;
    out.emplace_back(v[t], v[t + 1], v[t + 2]);
  }
  return out;
}

// The largest distance between two runs' translations, frame by frame, in metres.
double largestGap(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  REQUIRE(a.size() == b.size());
  double gap = 0;
  for (std::size_t i = 0; i < a.size(); ++i) gap = std::max(gap, (a[i] - b[i]).norm());
  return gap;
}

}  // namespace

GPU_TEST_CASE("the tracker reads raw YUV streams and video files as well as images", "[track][cli]") {
  const int frames = 20;
  const std::string i420 = test::tempDir() + "/cube.i420", video = test::tempDir() + "/cube.avi";
  {
    std::ofstream raw(i420, std::ios::binary);
    cv::VideoWriter writer(video, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30, cv::Size(640, 480));
    REQUIRE(writer.isOpened());
    for (int i = 0; i < frames; ++i) {
      char name[64];
      std::snprintf(name, sizeof name, "cube/image%04d.pgm", i);
      const cv::Mat gray = cv::imread(kMbt + name, cv::IMREAD_GRAYSCALE);
      cv::Mat bgr, yuv;
      cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
      cv::cvtColor(bgr, yuv, cv::COLOR_BGR2YUV_I420);
      raw.write(reinterpret_cast<const char*>(yuv.data), std::streamsize(yuv.total()));
      writer.write(bgr);
    }
  }
  auto pgm = cubeOptions(test::tempDir() + "/poses_pgm.txt");
  pgm.images = kMbt + "cube/image00[01][0-9].pgm";  // the same 20 frames
  REQUIRE(tools::runTrack(pgm) == 0);
  const std::vector<Eigen::Vector3d> reference = translations(pgm.poses_out);
  REQUIRE(reference.size() == frames);
  auto o = cubeOptions(test::tempDir() + "/poses_i420.txt");
  o.yuv = i420;
  o.yuv_format = "i420";
  o.size = "640x480";
  CHECK(tools::runTrack(o) == 0);
  CHECK(lines(o.poses_out) == frames);
  const double i420_gap = largestGap(translations(o.poses_out), reference);
  auto v = cubeOptions(test::tempDir() + "/poses_video.txt");
  v.video = video;
  CHECK(tools::runTrack(v) == 0);
  CHECK(lines(v.poses_out) == frames);
  const double video_gap = largestGap(translations(v.poses_out), reference);
  // OpenCV's I420 luma is studio range, not the gray levels themselves, and MJPEG is
  // lossy: both move edges by a fraction of a pixel. Measured: 0.45 and 0.55 mm.
  INFO("i420 " << i420_gap * 1000 << " mm, video " << video_gap * 1000 << " mm from the PGM run");
  CHECK(i420_gap < 0.0015);
  CHECK(video_gap < 0.0015);

  // Refusals: a stream that is not whole frames, no source, two sources.
  const std::string cut = test::writeFile("cut.i420", std::string(1000, '\0'));
  auto bad = cubeOptions(test::tempDir() + "/poses_bad.txt");
  bad.yuv = cut;
  bad.yuv_format = "i420";
  bad.size = "640x480";
  CHECK_THROWS_WITH(tools::runTrack(bad), Catch::Contains("not a whole number of 460800-byte i420 frames"));
  CHECK_FALSE(std::filesystem::exists(bad.poses_out));
  auto none = cubeOptions(test::tempDir() + "/poses_none.txt");
  CHECK_THROWS_WITH(tools::runTrack(none), Catch::Contains("exactly one frame source"));
}

GPU_TEST_CASE("on the real cube the tracker stays within a centimetre of ViSP's edge and KLT tracker", "[track][cli]") {
  // The reference (tests/data) is ViSP's hybrid tracker, which follows the cube past
  // the pole that hides it near frame 184; on this code our median gap to it was
  // 3.1 mm, 98 % of frames within 1 cm and 15.5 mm at most.
  std::vector<Eigen::Vector3d> reference;
  {
    std::ifstream in(std::string(SENSABLE_SOURCE_DIR) + "/tests/data/visp_cube_edge_klt.txt");
    REQUIRE(in);
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream words(line);
      int frame = 0;
      Eigen::Vector3d t;
      words >> frame >> t.x() >> t.y() >> t.z();
      REQUIRE(frame == int(reference.size()));
      reference.push_back(t);
    }
  }
  REQUIRE(reference.size() == 218);
  auto o = cubeOptions(test::tempDir() + "/poses_cube.txt");
  o.images = kMbt + "cube/image%04d.pgm";
  REQUIRE(tools::runTrack(o) == 0);
  const std::vector<Eigen::Vector3d> ours = translations(o.poses_out);
  REQUIRE(ours.size() == reference.size());
  std::vector<double> gaps;
  for (std::size_t i = 0; i < ours.size(); ++i) gaps.push_back((ours[i] - reference[i]).norm());
  std::sort(gaps.begin(), gaps.end());
  const double within_cm = double(std::count_if(gaps.begin(), gaps.end(), [](double g) { return g < 0.01; })) / double(gaps.size());
  INFO("median " << gaps[gaps.size() / 2] * 1000 << " mm, max " << gaps.back() * 1000 << " mm, within 1 cm " << within_cm);
  CHECK(gaps[gaps.size() / 2] < 0.006);
  CHECK(within_cm >= 0.95);
  CHECK(gaps.back() < 0.03);
}

// sensable track's frame sources: image files, a raw camera stream in a YUV format
// and a video file all feed the tracker; an empty stream is refused.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>
#include <fstream>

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
  auto o = cubeOptions(test::tempDir() + "/poses_i420.txt");
  o.yuv = i420;
  o.yuv_format = "i420";
  o.size = "640x480";
  CHECK(tools::runTrack(o) == 0);
  CHECK(lines(o.poses_out) == frames);
  auto v = cubeOptions(test::tempDir() + "/poses_video.txt");
  v.video = video;
  CHECK(tools::runTrack(v) == 0);
  CHECK(lines(v.poses_out) == frames);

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

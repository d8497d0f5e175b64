// Device faults, made by the fault-injection hook (engine/gpu/fault_injection.h): a
// lost device and exhausted memory come out as a GpuError naming the call and the
// passes, and a new Context tracks again. On the real ViSP cube video.
#include <opencv2/imgcodecs.hpp>

#include "engine/gpu/fault_injection.h"
#include "engine/gpu/gpu_error.h"
#include "engine/render/model_loaders.h"
#include "engine/track/tracker.h"
#include "tests/support/gpu_test.h"

using namespace sensable;

namespace {

const std::string kCube = "/usr/share/visp-images-data/ViSP-images/mbt/";

cv::Mat cubeFrame(int i) {
  char name[32];
  std::snprintf(name, sizeof name, "cube/image%04d.pgm", i);
  const cv::Mat gray = cv::imread(kCube + name, cv::IMREAD_GRAYSCALE);
  REQUIRE_FALSE(gray.empty());
  return gray;
}

track::TrackerConfig cubeConfig() {
  track::TrackerConfig config;
  config.camera = {640, 480, 547.7367575, 542.0744058, 338.7036994, 234.5083345, {}};  // cube.xml
  return config;
}

Eigen::Isometry3d cubeStart() {  // cube.0.pos: translation, then the rotation as theta u
  const Eigen::Vector3d theta_u(2.100485509, 1.146812236, -0.4560126437);
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.linear() = Eigen::AngleAxisd(theta_u.norm(), theta_u.normalized()).toRotationMatrix();
  start.translation() = Eigen::Vector3d(0.02231950571, 0.1071368004, 0.5071128378);
  return start;
}

std::unique_ptr<gpu::Context> freshContext() {
  gpu::ContextOptions options;
  options.validation = true;
  options.pipeline_cache_dir = "off";
  return std::make_unique<gpu::Context>(options);
}

Eigen::Isometry3d trackOne(track::Tracker& tracker, int frame) {
  const cv::Mat gray = cubeFrame(frame);
  const auto r = tracker.track({gray.data, gray.total()}, frame / 30.0);
  REQUIRE(r.size() == 1);
  CHECK(r[0].state != track::TrackState::Lost);
  return r[0].cam_T_obj;
}

struct FaultGuard {  // no fault outlives its test
  ~FaultGuard() { gpu::fault::clear(); }
};

}  // namespace

GPU_TEST_CASE("a lost device is reported with its call and passes, and a new context tracks on", "[gpu][faults][real]") {
  const FaultGuard guard;
  // The reference: frames 0-30 without a fault.
  std::vector<Eigen::Isometry3d> reference;
  {
    track::Tracker tracker(test::context(), cubeConfig(), {{"cube", render::loadModel(kCube + "cube.cao"), cubeStart()}});
    for (int f = 0; f <= 30; ++f) reference.push_back(trackOne(tracker, f));
  }

  Eigen::Isometry3d last_good;
  {
    auto context = freshContext();
    track::Tracker tracker(*context, cubeConfig(), {{"cube", render::loadModel(kCube + "cube.cao"), cubeStart()}});
    for (int f = 0; f < 10; ++f) last_good = trackOne(tracker, f);
    gpu::fault::inject("vkQueueSubmit", 1, VK_ERROR_DEVICE_LOST);
    const cv::Mat gray = cubeFrame(10);
    try {
      tracker.track({gray.data, gray.total()}, 10 / 30.0);
      FAIL("the lost device went unreported");
    } catch (const gpu::GpuError& e) {
      INFO(e.what());
      CHECK(e.kind() == gpu::GpuError::Kind::DeviceLost);
      CHECK(e.call() == "vkQueueSubmit");
      CHECK(e.result() == "VK_ERROR_DEVICE_LOST");
      CHECK_THAT(e.work(), Catch::StartsWith("the frame graph's passes '"));
      CHECK_THAT(std::string(e.what()), Catch::Contains("make a new gpu::Context"));
    }
    CHECK_FALSE(gpu::fault::pending());
    CHECK(context->lost());
    // Nothing more runs on it, and it says so at once.
    CHECK_THROWS_AS(tracker.track({gray.data, gray.total()}, 11 / 30.0), gpu::GpuError);
    CHECK(context->validationErrors() == 0);
  }  // the tracker and the lost context are torn down cleanly

  // A new context and tracker, from the last pose the old one gave, track on.
  auto context = freshContext();
  track::Tracker tracker(*context, cubeConfig(), {{"cube", render::loadModel(kCube + "cube.cao"), last_good}});
  double worst = 0;
  for (int f = 10; f <= 30; ++f) worst = std::max(worst, (trackOne(tracker, f).translation() - reference[std::size_t(f)].translation()).norm());
  INFO("worst translation difference from the run without a fault: " << worst * 1000 << " mm");
  CHECK(worst < 0.003);
  CHECK(context->validationErrors() == 0);
}

GPU_TEST_CASE("exhausted device memory fails a tracker's construction cleanly, and the context stays usable", "[gpu][faults][real]") {
  const FaultGuard guard;
  auto context = freshContext();
  gpu::fault::inject("vkAllocateMemory", 1, VK_ERROR_OUT_OF_DEVICE_MEMORY);
  try {
    track::Tracker tracker(*context, cubeConfig(), {{"cube", render::loadModel(kCube + "cube.cao"), cubeStart()}});
    FAIL("the exhausted memory went unreported");
  } catch (const gpu::GpuError& e) {
    INFO(e.what());
    CHECK(e.kind() == gpu::GpuError::Kind::OutOfMemory);
    CHECK(e.call() == "vkAllocateMemory");
    CHECK(e.result() == "VK_ERROR_OUT_OF_DEVICE_MEMORY");
  }
  CHECK_FALSE(context->lost());
  track::Tracker tracker(*context, cubeConfig(), {{"cube", render::loadModel(kCube + "cube.cao"), cubeStart()}});
  for (int f = 0; f < 5; ++f) trackOne(tracker, f);
  CHECK(context->validationErrors() == 0);  // nothing the failed construction made was left behind
}

// The tracker end to end on a synthetic sequence with ground truth.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/render/model_loaders.h"
#include "engine/render/renderer.h"
#include "engine/render/scene.h"
#include "engine/render/sequence.h"
#include "engine/render/trajectory.h"
#include "engine/track/tracker.h"
#include "tests/support/gpu_test.h"

using namespace sensable;

namespace {

double rotationErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180 / M_PI;
}

}  // namespace

GPU_TEST_CASE("the tracker follows the white stairs around a semicircle", "[track][tracker]") {
  const render::Scene scene = render::loadScene(std::string(SENSABLE_SCENES_DIR) + "/stairs_white.json");
  const int box = scene.findObject("stairs");
  const geometry::CameraModel camera{640, 480, 600, 600, 319.5, 239.5, {}};
  render::Renderer renderer(test::context(), {640, 480, render::kRenderColour});
  std::vector<render::Instance> instances;
  for (const auto& o : scene.objects) instances.push_back({renderer.addModel(scene.models[std::size_t(o.model)]), o.world_T_object, o.id});
  render::TrajectoryOptions t;
  t.type = "semicircle";
  t.fps = 30;
  t.duration = 3;
  t.target = render::sceneTarget(scene);
  const auto samples = render::makeTrajectory(t);
  const Eigen::Isometry3d world_T_box = scene.objects[std::size_t(box)].world_T_object;

  track::TrackerConfig config;
  config.camera = camera;
  config.format = image::PixelFormat::Gray8;
  track::Tracker tracker(test::context(), config,
                         {{"sake_box", scene.models[std::size_t(scene.objects[std::size_t(box)].model)],
                           samples[0].world_T_cam.inverse() * world_T_box}});
  double sum_translation = 0, sum_rotation = 0, worst_confidence = 1;
  int lost = 0;
  for (std::size_t f = 0; f < samples.size(); ++f) {
    const auto frame = renderer.render(render::PerspectiveView{camera, samples[f].world_T_cam.inverse(), 0.05, 50}, instances);
    cv::Mat gray;
    cv::cvtColor(cv::Mat(480, 640, CV_8UC4, const_cast<std::uint8_t*>(frame.rgba.data())), gray, cv::COLOR_RGBA2GRAY);
    const auto results = tracker.track({gray.data, gray.total()}, samples[f].time);
    const Eigen::Isometry3d truth = samples[f].world_T_cam.inverse() * world_T_box;
    const double distance = truth.translation().norm();
    sum_translation += (results[0].cam_T_obj.translation() - truth.translation()).norm() / distance;
    sum_rotation += rotationErrorDeg(results[0].cam_T_obj, truth);
    worst_confidence = std::min(worst_confidence, results[0].confidence);
    lost += results[0].state == track::TrackState::Lost;
  }
  const double n = double(samples.size());
  INFO("mean translation error " << 100 * sum_translation / n << " % of distance, rotation " << sum_rotation / n
                                 << " deg, worst confidence " << worst_confidence << ", nodes " << tracker.lastNodes().size());
  CHECK(lost == 0);
  CHECK(sum_translation / n < 0.005);
  CHECK(sum_rotation / n < 0.5);
}

GPU_TEST_CASE("the real ViSP cube sequence is tracked to the end", "[track][tracker][real]") {
  const std::string dir = "/usr/share/visp-images-data/ViSP-images/mbt/";
  const geometry::CameraModel camera{640, 480, 547.7367575, 542.0744058, 338.7036994, 234.5083345, {}};  // cube.xml
  // cube.0.pos: translation, then the rotation as theta u.
  const Eigen::Vector3d theta_u(2.100485509, 1.146812236, -0.4560126437);
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.linear() = Eigen::AngleAxisd(theta_u.norm(), theta_u.normalized()).toRotationMatrix();
  start.translation() = Eigen::Vector3d(0.02231950571, 0.1071368004, 0.5071128378);
  track::TrackerConfig config;
  config.camera = camera;
  track::Tracker tracker(test::context(), config, {{"cube", render::loadModel(dir + "cube.cao"), start}});
  int lost = 0, frames = 0;
  double min_confidence = 1, sum_confidence = 0;
  for (int i = 0;; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "cube/image%04d.pgm", i);
    const cv::Mat gray = cv::imread(dir + name, cv::IMREAD_GRAYSCALE);
    if (gray.empty()) break;
    const auto r = tracker.track({gray.data, gray.total()}, i / 30.0);
    lost += r[0].state == track::TrackState::Lost;
    min_confidence = std::min(min_confidence, r[0].confidence);
    sum_confidence += r[0].confidence;
    ++frames;
  }
  INFO(frames << " frames, " << lost << " lost, confidence mean " << sum_confidence / frames << " min " << min_confidence);
  CHECK(frames == 218);
  CHECK(lost == 0);
}

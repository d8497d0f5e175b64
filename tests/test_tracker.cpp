// The tracker end to end on a synthetic sequence with ground truth.
#include <opencv2/imgproc.hpp>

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

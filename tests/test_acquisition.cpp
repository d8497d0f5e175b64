// Re-acquisition: an object hidden for a second that reappears elsewhere is found
// again by automatic initialisation, and nothing is "found" while it is hidden.
#include <catch2/catch.hpp>

#include <random>
#include <sstream>

#include "engine/eval/pose_metrics.h"
#include "engine/init/acquisition.h"
#include "engine/render/renderer.h"
#include "engine/render/scene.h"
#include "engine/render/trajectory.h"
#include "tests/support/gpu_test.h"

using namespace sensable;

GPU_TEST_CASE("an object hidden for a second, then shown elsewhere, is re-acquired within half a second", "[init][gpu][acquisition]") {
  const render::Scene scene = render::loadScene(std::string(SENSABLE_SCENES_DIR) + "/cereal_box.json");
  const int box = scene.findObject("cereal_box");
  REQUIRE(box >= 0);
  const geometry::CameraModel camera{640, 480, 600, 600, 319.5, 239.5, {}};
  const Eigen::Isometry3d world_T_a = scene.objects[std::size_t(box)].world_T_object;
  // Shown again 20 cm to the side and turned by 35 degrees.
  Eigen::Isometry3d world_T_b = world_T_a;
  world_T_b.translation() += Eigen::Vector3d(-0.05, -0.2, 0);
  world_T_b.linear() = Eigen::AngleAxisd(35 * M_PI / 180, Eigen::Vector3d::UnitZ()) * world_T_a.linear();
  const Eigen::Isometry3d cam_T_world = render::lookAt({0.75, -0.35, 1.15}, world_T_a.translation() + Eigen::Vector3d(-0.03, -0.1, 0.1)).inverse();

  render::Renderer renderer(test::context(), {camera.width, camera.height, render::kRenderColour});
  std::vector<render::Instance> clutter;
  render::Instance shown;
  for (const render::SceneObject& o : scene.objects) {
    const render::Instance instance{renderer.addModel(scene.models[std::size_t(o.model)]), o.world_T_object, o.id};
    if (o.name == "cereal_box") shown = instance;
    else clutter.push_back(instance);
  }
  track::TrackerConfig config;
  config.camera = camera;
  init::AcquisitionOptions options;
  options.init.cache_dir = "off";
  init::AcquiringTracker tracker(test::context(), config,
                                 {{"cereal_box", scene.models[std::size_t(scene.objects[std::size_t(box)].model)], std::nullopt,
                                   cam_T_world * world_T_a}},
                                 options);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 2);
  const int fps = 30, hidden_from = 30, shown_again = 60, frames = 105;
  int lost_at = -1, found_at = -1, resumed_at = -1, found_while_hidden = 0, lost_after = 0;
  Eigen::Isometry3d found_pose = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d last = Eigen::Isometry3d::Identity();
  std::ostringstream log;
  for (int f = 0; f < frames; ++f) {
    std::vector<render::Instance> instances = clutter;
    if (f < hidden_from || f >= shown_again) {
      shown.world_T_model = f < hidden_from ? world_T_a : world_T_b;
      instances.push_back(shown);
    }
    const render::RenderResult image = renderer.render({camera, cam_T_world, 0.02, 50}, instances);
    std::vector<std::uint8_t> gray(image.rgba.size() / 4);
    for (std::size_t p = 0; p < gray.size(); ++p)
      gray[p] = std::uint8_t(std::clamp(0.299 * image.rgba[4 * p] + 0.587 * image.rgba[4 * p + 1] + 0.114 * image.rgba[4 * p + 2] + noise(rng), 0.0, 255.0));
    const init::AcquiredResult r = tracker.track(gray, f / double(fps))[0];
    if (r.event != init::AcquisitionEvent::None) UNSCOPED_INFO("frame " << f << ": " << init::acquisitionEventName(r.event));
    if (r.event == init::AcquisitionEvent::Lost && lost_at < 0) lost_at = f;
    if (r.event == init::AcquisitionEvent::Found) {
      if (f < shown_again) ++found_while_hidden;
      else if (found_at < 0) found_at = f, found_pose = r.init.cam_T_obj;
    }
    if (r.event == init::AcquisitionEvent::Resumed && f > shown_again && resumed_at < 0) resumed_at = f;
    last = r.track.cam_T_obj;
    if (resumed_at >= 0 && r.track.state == track::TrackState::Lost) ++lost_after;
    if (f >= shown_again - 1 && f < shown_again + 12) {
      const Eigen::Isometry3d t = cam_T_world * world_T_b;
      log << "frame " << f << " confidence " << r.track.confidence << ", error " << eval::translationError(last, t) * 1000 << " mm "
          << eval::rotationErrorDeg(last, t) << " deg" << (r.attempted ? ", initialisation: " + std::string(r.init.ok ? "ok" : r.init.why) : "")
          << "\n";
    }
  }
  INFO(log.str());
  CHECK(lost_at >= hidden_from);
  CHECK(lost_at < hidden_from + 10);
  CHECK(found_while_hidden == 0);
  REQUIRE(found_at >= shown_again);
  CHECK(resumed_at == found_at + 1);
  CHECK(resumed_at - shown_again <= fps / 2);  // within 0.5 s of reappearing
  // The pose handed over is accurate, and tracking from it is not lost again. (The
  // tracker itself may then drift on this printed box: see the closing note.)
  const Eigen::Isometry3d truth = cam_T_world * world_T_b;
  CHECK(eval::translationError(found_pose, truth) < 0.005);
  CHECK(eval::rotationErrorDeg(found_pose, truth) < 1);
  CHECK(lost_after == 0);
}

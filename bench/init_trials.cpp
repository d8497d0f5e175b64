#include "bench/init_trials.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "engine/core/error.h"
#include "engine/eval/pose_metrics.h"
#include "engine/render/renderer.h"
#include "engine/render/scene.h"
#include "engine/render/trajectory.h"

namespace sensable::bench {

int InitTrials::correct() const {
  return int(std::count_if(trials.begin(), trials.end(), [](const InitTrial& t) { return t.correct; }));
}
int InitTrials::reported() const {
  return int(std::count_if(trials.begin(), trials.end(), [](const InitTrial& t) { return t.ok; }));
}

InitTrialOptions stairsTrials() {
  InitTrialOptions o;
  o.scene = std::string(SENSABLE_SCENES_DIR) + "/stairs_brick.json";
  o.object = "stairs";
  // Seen from the front (they climb along +x). The brick repeats, so the ratio test is
  // Lowe's 0.8 rather than 0.6, which rejects most matches on a repeated pattern.
  o.init.views.min_azimuth_deg = 120, o.init.views.max_azimuth_deg = 240;
  o.init.views.min_elevation_deg = 5, o.init.views.max_elevation_deg = 45;
  o.init.match.ratio = 0.8;
  // The brick repeats: views closer together keep more matches. 16 views found 83 of
  // 100 cameras, 32 find 98.
  o.init.views.views = 32;
  return o;
}

InitTrialOptions boxTrials() {
  InitTrialOptions o;
  o.scene = std::string(SENSABLE_SCENES_DIR) + "/cereal_box.json";
  o.object = "cereal_box";
  o.init.views.views = 32;  // 12 views found 90-91 of 100 cameras, 32 find all
  return o;
}

InitTrials runInitTrials(gpu::Context& context, const InitTrialOptions& o) {
  const render::Scene scene = render::loadScene(o.scene);
  const int target = scene.findObject(o.object);
  if (target < 0) throw InputError(o.scene, "object", "has no object named '" + o.object + "'");
  const render::SceneObject& object = scene.objects[std::size_t(target)];
  const render::Model& model = scene.models[std::size_t(object.model)];
  init::Initializer initializer(context, model, o.camera, o.init);

  render::Renderer renderer(context, {o.camera.width, o.camera.height, render::kRenderColour});
  std::vector<int> ids;
  for (const render::Model& m : scene.models) ids.push_back(renderer.addModel(m));
  std::vector<render::Instance> instances;
  for (const render::SceneObject& s : scene.objects) instances.push_back({ids[std::size_t(s.model)], s.world_T_object, s.id});

  const render::Bounds bounds = model.bounds();
  const Eigen::Vector3d centre = object.world_T_object * (0.5 * (bounds.min + bounds.max)).cast<double>();
  const double radius = 0.5 * double(bounds.size().norm());
  const double half_side = 0.5 * std::min(o.camera.width / o.camera.fx, o.camera.height / o.camera.fy);
  const init::ViewSphere& band = o.init.views;
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> unit(0, 1);
  std::normal_distribution<double> noise(0, o.noise_sigma);
  InitTrials out;
  for (int i = 0; i < o.trials; ++i) {
    // A camera inside the views' band, at a random distance, aimed near the object, rolled.
    const double fill = o.min_fill + (o.max_fill - o.min_fill) * unit(rng);
    const double distance = radius / std::sin(std::atan(fill * half_side));
    const double elevation = (band.min_elevation_deg + (band.max_elevation_deg - band.min_elevation_deg) * unit(rng)) * M_PI / 180;
    const double azimuth = (band.min_azimuth_deg + (band.max_azimuth_deg - band.min_azimuth_deg) * unit(rng)) * M_PI / 180;
    const Eigen::Vector3d local(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    const Eigen::Vector3d eye = centre + distance * (object.world_T_object.linear() * local);
    const Eigen::Vector3d aim = centre + 0.15 * radius * Eigen::Vector3d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
    const double roll = (unit(rng) - 0.5) * 30 * M_PI / 180;
    const Eigen::Isometry3d cam_T_world =
        Eigen::Isometry3d(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ())) * render::lookAt(eye, aim).inverse();
    const render::RenderResult frame = renderer.render({o.camera, cam_T_world, 0.02, 50}, instances);
    std::vector<std::uint8_t> gray(frame.rgba.size() / 4);
    for (std::size_t p = 0; p < gray.size(); ++p) {
      const double y = 0.299 * frame.rgba[4 * p] + 0.587 * frame.rgba[4 * p + 1] + 0.114 * frame.rgba[4 * p + 2] + noise(rng);
      gray[p] = std::uint8_t(std::clamp(std::lround(y), 0l, 255l));
    }
    InitTrial t;
    const auto t0 = std::chrono::steady_clock::now();
    t.result = initializer.initialise(gray);
    t.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    t.ok = t.result.ok;
    t.distance_m = distance;
    const Eigen::Isometry3d truth = cam_T_world * object.world_T_object;
    if (t.ok) {
      t.translation_error_mm = 1000 * eval::translationError(t.result.cam_T_obj, truth);
      t.rotation_error_deg = eval::rotationErrorDeg(t.result.cam_T_obj, truth);
      t.correct = t.translation_error_mm <= 10 * o.success_cm_per_m * distance && t.rotation_error_deg <= o.success_deg;
    }
    out.trials.push_back(t);
  }
  return out;
}

}  // namespace sensable::bench

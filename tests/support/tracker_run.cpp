#include "tests/support/tracker_run.h"

#include <algorithm>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/render/renderer.h"
#include "tests/support/gpu_test.h"

namespace sensable::test {

std::vector<TrackedFrame> runTracker(const render::Scene& scene, const std::vector<std::string>& names,
                              const std::vector<render::CameraSample>& samples, const geometry::CameraModel& camera,
                              track::TrackerConfig config, double noise,
                              const std::function<void(std::size_t, std::vector<render::Instance>&)>& extra,
                              const render::Model* extra_model, bool known_occluders, std::size_t max_extra,
                                     bool restart_each_frame) {
  render::Renderer renderer(context(), {camera.width, camera.height, render::kRenderColour});
  std::vector<render::Instance> instances;
  for (const auto& o : scene.objects) instances.push_back({renderer.addModel(scene.models[std::size_t(o.model)]), o.world_T_object, o.id});
  const int extra_id = extra_model ? renderer.addModel(*extra_model) : -1;
  std::vector<track::TrackedObject> objects;
  std::vector<Eigen::Isometry3d> world_T;
  for (const auto& name : names) {
    const auto& o = scene.objects[std::size_t(scene.findObject(name))];
    world_T.push_back(o.world_T_object);
    objects.push_back({name, scene.models[std::size_t(o.model)], samples[0].world_T_cam.inverse() * o.world_T_object});
  }
  config.camera = camera;
  std::vector<render::Model> occluders;
  std::vector<Eigen::Isometry3d> world_T_occluder;  // the scene's untracked objects, then the extra instances
  if (known_occluders) {
    for (const auto& o : scene.objects)
      if (std::find(names.begin(), names.end(), o.name) == names.end()) {
        occluders.push_back(scene.models[std::size_t(o.model)]);
        world_T_occluder.push_back(o.world_T_object);
      }
    if (extra_model)
      for (std::size_t k = 0; k < max_extra; ++k) occluders.push_back(*extra_model);
  }
  const std::size_t fixed = world_T_occluder.size();
  track::Tracker tracker(context(), config, objects, occluders);
  cv::RNG rng(5);
  std::vector<TrackedFrame> out;
  for (std::size_t f = 0; f < samples.size(); ++f) {
    std::vector<render::Instance> all = instances;
    if (extra) {
      extra(f, all);
      for (auto& i : all)
        if (i.model < 0) i.model = extra_id;
    }
    if (known_occluders) {
      const Eigen::Isometry3d cam_T_world = samples[f].world_T_cam.inverse();
      for (std::size_t k = 0; k < fixed; ++k) tracker.setOccluderPose(k, cam_T_world * world_T_occluder[k]);
      std::size_t next = fixed;
      for (std::size_t i = instances.size(); i < all.size(); ++i) {
        if (next == occluders.size()) throw std::invalid_argument("runTracker: more extra instances than max_extra");
        tracker.setOccluderPose(next++, cam_T_world * all[i].world_T_model);
      }
      for (; next < occluders.size(); ++next) tracker.setOccluderPose(next, std::nullopt);
    }
    const auto img = renderer.render(render::PerspectiveView{camera, samples[f].world_T_cam.inverse(), 0.02, 50}, all);
    cv::Mat gray;
    cv::cvtColor(cv::Mat(camera.height, camera.width, CV_8UC4, const_cast<std::uint8_t*>(img.rgba.data())), gray, cv::COLOR_RGBA2GRAY);
    if (noise > 0) {
      cv::Mat n(gray.size(), CV_32F), g;
      rng.fill(n, cv::RNG::NORMAL, 0, noise);
      gray.convertTo(g, CV_32F);
      g += n;
      g.convertTo(gray, CV_8U);
    }
    TrackedFrame fr;
    for (const auto& w : world_T) fr.truth.push_back(samples[f].world_T_cam.inverse() * w);
    if (restart_each_frame)
      for (std::size_t k = 0; k < fr.truth.size(); ++k) tracker.resetPose(k, fr.truth[k]);
    fr.results = tracker.track({gray.data, gray.total()}, samples[f].time);
    out.push_back(fr);
  }
  return out;
}

}  // namespace sensable::test

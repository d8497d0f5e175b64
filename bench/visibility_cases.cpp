#include "bench/visibility_cases.h"

#include <cmath>
#include <random>

#include "engine/render/shapes.h"
#include "engine/render/trajectory.h"

namespace sensable::bench {

std::vector<visibility::Viewpoint> randomViewpoints(const render::Scene& scene, int target, int count, const ViewpointCases& cases) {
  const render::SceneObject& object = scene.objects.at(std::size_t(target));
  const render::Bounds bounds = scene.models.at(object.model).bounds();
  const Eigen::Vector3d centre = object.world_T_object * ((bounds.min + bounds.max) / 2).cast<double>();
  const double radius = double(bounds.size().norm()) / 2;
  std::mt19937 random(cases.seed);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<visibility::Viewpoint> views;
  for (int i = 0; i < count; ++i) {
    const double distance = radius * (cases.min_distance + (cases.max_distance - cases.min_distance) * unit(random));
    const double bearing = 2 * M_PI * unit(random);
    const double elevation = (5 + 55 * unit(random)) * M_PI / 180;
    const Eigen::Vector3d eye =
        centre + distance * Eigen::Vector3d(std::cos(bearing) * std::cos(elevation), std::sin(bearing) * std::cos(elevation), std::sin(elevation));
    const Eigen::Vector3d aim = centre + cases.aim_jitter * distance * Eigen::Vector3d(unit(random) - 0.5, unit(random) - 0.5, unit(random) - 0.5);
    visibility::Viewpoint view;
    view.cam_T_world = render::lookAt(eye, aim).inverse();
    if (cases.arm_model >= 0 && unit(random) < cases.arm_probability) {
      // Somewhere on the line of sight, turned at random, a little off it.
      const double along = 0.15 + 0.5 * unit(random);
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translation() = eye + along * (centre - eye) + 0.1 * Eigen::Vector3d(unit(random) - 0.5, unit(random) - 0.5, unit(random) - 0.5);
      Eigen::Vector3d axis(unit(random) - 0.5, unit(random) - 0.5, unit(random) - 0.5);
      if (axis.norm() < 1e-6) axis = Eigen::Vector3d::UnitZ();
      pose.linear() = Eigen::AngleAxisd(M_PI * unit(random), axis.normalized()).toRotationMatrix();
      view.extra.push_back({cases.arm_model, pose});
    }
    views.push_back(std::move(view));
  }
  return views;
}

render::Model armModel() {
  render::Model model;
  model.source = "arm";
  model.meshes.push_back(render::box({0.06f, 0.06f, 0.4f}));
  model.nodes.push_back(render::Node{"arm", -1, Eigen::Affine3f::Identity(), {0}, {}});
  return model;
}

geometry::CameraModel visibilityCamera() {
  geometry::CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  camera.fx = camera.fy = 640;
  camera.cx = 319.5;
  camera.cy = 239.5;
  return camera;
}

}  // namespace sensable::bench

#include "engine/visibility/view_geometry.h"

#include <algorithm>
#include <string>

#include "engine/core/error.h"
#include "engine/render/scene.h"

namespace sensable::visibility {

std::vector<Eigen::Vector3f> placedCorners(const render::Model& model, const Eigen::Isometry3d& world_T_model) {
  std::vector<Eigen::Vector3f> corners = model.trianglePositions();
  const Eigen::Isometry3f pose = world_T_model.cast<float>();
  for (Eigen::Vector3f& p : corners) p = pose * p;
  return corners;
}

std::vector<std::vector<Eigen::Vector3f>> objectCorners(const render::Scene& scene) {
  std::vector<std::vector<Eigen::Vector3f>> corners;
  for (const render::SceneObject& object : scene.objects) corners.push_back(placedCorners(scene.models.at(object.model), object.world_T_object));
  return corners;
}

void appendExtraCorners(const Viewpoint& view, const std::vector<std::vector<Eigen::Vector3f>>& extra_models,
                        std::vector<Eigen::Vector3f>& corners) {
  for (const ExtraInstance& instance : view.extra) {
    if (instance.model < 0 || std::size_t(instance.model) >= extra_models.size())
      throw InputError("visibility query", "extra.model", std::to_string(instance.model) + " was not added as an extra model");
    const Eigen::Isometry3f pose = instance.world_T_model.cast<float>();
    for (const Eigen::Vector3f& p : extra_models[std::size_t(instance.model)]) corners.push_back(pose * p);
  }
}

PlaneRegion intersection(const PlaneRegion& a, const PlaneRegion& b) {
  return {std::max(a.u0, b.u0), std::max(a.v0, b.v0), std::min(a.u1, b.u1), std::min(a.v1, b.v1)};
}

PlaneRegion extendedPlane(const geometry::CameraModel& camera, double guard_band) {
  return {-guard_band * camera.width, -guard_band * camera.height, (1 + guard_band) * camera.width,
          (1 + guard_band) * camera.height};
}

PlaneRegion projectedRegion(std::span<const Eigen::Vector3f> points_cam, const geometry::CameraModel& camera, double near_plane,
                            const PlaneRegion& plane) {
  PlaneRegion region{plane.u1, plane.v1, plane.u0, plane.v0};
  for (const Eigen::Vector3f& p : points_cam) {
    if (!(p.z() > near_plane)) return plane;
    const double u = camera.fx * p.x() / p.z() + camera.cx + 0.5, v = camera.fy * p.y() / p.z() + camera.cy + 0.5;
    region.u0 = std::min(region.u0, u), region.u1 = std::max(region.u1, u);
    region.v0 = std::min(region.v0, v), region.v1 = std::max(region.v1, v);
  }
  return intersection(region, plane);
}

}  // namespace sensable::visibility

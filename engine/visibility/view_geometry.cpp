#include "engine/visibility/view_geometry.h"

#include <algorithm>
#include <cmath>
#include <array>
#include <map>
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

void checkExtraModels(const Viewpoint& view, std::size_t extra_models) {
  for (const ExtraInstance& instance : view.extra)
    if (instance.model < 0 || std::size_t(instance.model) >= extra_models)
      throw InputError("visibility query", "extra.model", std::to_string(instance.model) + " was not added as an extra model");
}

void appendExtraCorners(const Viewpoint& view, const std::vector<std::vector<Eigen::Vector3f>>& extra_models,
                        std::vector<Eigen::Vector3f>& corners) {
  checkExtraModels(view, extra_models.size());
  for (const ExtraInstance& instance : view.extra) {
    const Eigen::Isometry3f pose = instance.world_T_model.cast<float>();
    for (const Eigen::Vector3f& p : extra_models[std::size_t(instance.model)]) corners.push_back(pose * p);
  }
}

namespace {

// Union-find over triangles.
std::size_t rootOf(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

std::vector<signed char> outwardWinding(const std::vector<Eigen::Vector3f>& corners) {
  const std::size_t triangles = corners.size() / 3;
  if (triangles == 0) return {};
  // Corners matched to 10 um. Closed parts that touch (the boards of a cupboard) still
  // balance their edges.
  using Point = std::array<long long, 3>;
  const auto point = [](const Eigen::Vector3f& p) {
    return Point{std::llround(double(p.x()) * 1e5), std::llround(double(p.y()) * 1e5), std::llround(double(p.z()) * 1e5)};
  };
  std::map<std::pair<Point, Point>, std::vector<std::size_t>> directed;  // the triangles along each directed edge
  for (std::size_t t = 0; t < triangles; ++t)
    for (int k = 0; k < 3; ++k) directed[{point(corners[3 * t + k]), point(corners[3 * t + (k + 1) % 3])}].push_back(t);
  std::vector<std::size_t> parent(triangles);
  for (std::size_t t = 0; t < triangles; ++t) parent[t] = t;
  for (const auto& [edge, along] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    if (reverse == directed.end() || reverse->second.size() != along.size()) return {};
    for (const std::size_t t : along) parent[rootOf(parent, t)] = rootOf(parent, reverse->second.front());
  }
  std::vector<double> volume(triangles, 0.0);  // six times each part's signed volume, at its root
  for (std::size_t t = 0; t < triangles; ++t) {
    const Eigen::Vector3d a = corners[3 * t].cast<double>(), b = corners[3 * t + 1].cast<double>(), c = corners[3 * t + 2].cast<double>();
    volume[rootOf(parent, t)] += a.dot(b.cross(c));
  }
  std::vector<signed char> winding(triangles);
  for (std::size_t t = 0; t < triangles; ++t) {
    const double v = volume[rootOf(parent, t)];
    if (!(std::abs(v) > 1e-12)) return {};  // encloses nothing: a surface with twin faces
    winding[t] = v > 0 ? 1 : -1;
  }
  return winding;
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

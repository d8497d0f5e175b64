#include "engine/visibility/reference.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"
#include "engine/core/parallel_for.h"
#include "engine/visibility/view_geometry.h"

namespace sensable::visibility {
ReferenceVisibility::ReferenceVisibility(const render::Scene& scene) {
  const std::vector<std::vector<Eigen::Vector3f>> corners = objectCorners(scene);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    std::vector<Eigen::Vector3f> others;
    for (std::size_t j = 0; j < corners.size(); ++j)
      if (j != i) others.insert(others.end(), corners[j].begin(), corners[j].end());
    objects_.push_back({TriangleBvh(corners[i]), TriangleBvh(others)});
  }
}

int ReferenceVisibility::addExtraModel(const render::Model& model) {
  extra_corners_.push_back(model.trianglePositions());
  return int(extra_corners_.size()) - 1;
}

std::vector<ViewVisibility> ReferenceVisibility::evaluate(const VisibilityQuery& query, std::span<const Viewpoint> viewpoints,
                                                          int supersampling) const {
  query.validate(viewpoints.size(), objects_.size());
  if (supersampling < 1 || supersampling > 64)
    throw InputError("visibility reference", "supersampling", "expected 1 to 64 samples per pixel side");
  std::vector<ViewVisibility> results(viewpoints.size());
  parallelFor(viewpoints.size(), [&](std::size_t i) { results[i] = evaluateOne(query, viewpoints[i], supersampling); });
  return results;
}

ViewVisibility ReferenceVisibility::evaluateOne(const VisibilityQuery& query, const Viewpoint& view, int s) const {
  const geometry::CameraModel camera = query.scaledCamera();
  const Object& target = objects_[std::size_t(query.target)];
  const float near_plane = float(query.near_plane), far_plane = float(query.far_plane);
  ViewVisibility result;
  std::vector<Eigen::Vector3f> extra;
  appendExtraCorners(view, extra_corners_, extra);
  if (target.alone.empty()) return result;
  const TriangleBvh extra_bvh(extra);
  const Eigen::Isometry3d world_T_cam = view.cam_T_world.inverse();
  const Eigen::Vector3f origin = world_T_cam.translation().cast<float>();
  const Eigen::Matrix3f rotation = world_T_cam.linear().cast<float>();
  // Samples j cover [j / s, (j + 1) / s) of the plane; only those over the target's box.
  const BvhNode& box = target.alone.nodes()[0];
  std::vector<Eigen::Vector3f> box_cam;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3f world((corner & 1) ? box.max.x() : box.min.x(), (corner & 2) ? box.max.y() : box.min.y(),
                                (corner & 4) ? box.max.z() : box.min.z());
    box_cam.push_back(view.cam_T_world.cast<float>() * world);
  }
  const PlaneRegion region = projectedRegion(box_cam, camera, query.near_plane, extendedPlane(camera, query.guard_band));
  const long column0 = long(std::floor(region.u0 * s)), column1 = long(std::ceil(region.u1 * s));
  const long row0 = long(std::floor(region.v0 * s)), row1 = long(std::ceil(region.v1 * s));
  long alone = 0, inside = 0, unoccluded = 0;
  for (long row = row0; row < row1; ++row) {
    const double v = (row + 0.5) / s;  // framebuffer coordinate
    const bool row_inside = v >= 0 && v < camera.height;
    for (long column = column0; column < column1; ++column) {
      const double u = (column + 0.5) / s;
      const Eigen::Vector3f ray_cam(float((u - 0.5 - camera.cx) / camera.fx), float((v - 0.5 - camera.cy) / camera.fy), 1.0f);
      const Eigen::Vector3f direction = rotation * ray_cam;  // its parameter is the camera-frame depth
      const float depth = target.alone.nearestHit(origin, direction, near_plane, far_plane);
      if (depth == TriangleBvh::kNoHit) continue;
      ++alone;
      if (!row_inside || u < 0 || u >= camera.width) continue;
      ++inside;
      const float in_front = depth * float(1 - kContactTolerance);
      if (!target.environment.anyHit(origin, direction, near_plane, in_front) && !extra_bvh.anyHit(origin, direction, near_plane, in_front))
        ++unoccluded;
    }
  }
  result.target_pixels = double(inside) / (s * s);
  if (inside > 0) {
    result.in_image = double(inside) / double(alone);
    result.unoccluded = double(unoccluded) / double(inside);
  }
  return result;
}

}  // namespace sensable::visibility

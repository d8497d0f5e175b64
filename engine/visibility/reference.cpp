#include "engine/visibility/reference.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"

namespace sensable::visibility {
namespace {

std::vector<Eigen::Vector3f> placedCorners(const render::Model& model, const Eigen::Isometry3d& world_T_model) {
  std::vector<Eigen::Vector3f> corners = model.trianglePositions();
  const Eigen::Isometry3f pose = world_T_model.cast<float>();
  for (Eigen::Vector3f& p : corners) p = pose * p;
  return corners;
}

// The sample columns or rows [begin, end) of a supersampled extended plane that
// the target's projection can reach.
struct SampleSpan {
  long begin = 0, end = 0;
};

// Bounds of the target's projection on the extended plane, in samples; the whole
// plane when a corner of its box is not in front of the near plane.
std::pair<SampleSpan, SampleSpan> targetSpans(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const Eigen::Isometry3d& cam_T_world,
                                              const geometry::CameraModel& camera, double near_plane, double guard, int s) {
  const double x_lo = -guard * camera.width, x_hi = (1 + guard) * camera.width;
  const double y_lo = -guard * camera.height, y_hi = (1 + guard) * camera.height;
  double u0 = x_hi, u1 = x_lo, v0 = y_hi, v1 = y_lo;
  bool whole = false;
  for (int corner = 0; corner < 8 && !whole; ++corner) {
    const Eigen::Vector3d world((corner & 1) ? hi.x() : lo.x(), (corner & 2) ? hi.y() : lo.y(), (corner & 4) ? hi.z() : lo.z());
    const Eigen::Vector3d p = cam_T_world * world;
    if (p.z() < near_plane) {
      whole = true;
      break;
    }
    // Framebuffer coordinates: pixel i spans [i, i + 1), OpenCV's pixel centre i is i + 0.5.
    const double u = camera.fx * p.x() / p.z() + camera.cx + 0.5, v = camera.fy * p.y() / p.z() + camera.cy + 0.5;
    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
  }
  if (whole) u0 = x_lo, u1 = x_hi, v0 = y_lo, v1 = y_hi;
  auto span = [s](double a, double b, double lo_edge, double hi_edge) {
    a = std::clamp(a, lo_edge, hi_edge), b = std::clamp(b, lo_edge, hi_edge);
    return SampleSpan{long(std::floor(a * s)), long(std::ceil(b * s))};
  };
  return {span(u0, u1, x_lo, x_hi), span(v0, v1, y_lo, y_hi)};
}

}  // namespace

ReferenceVisibility::ReferenceVisibility(const render::Scene& scene) {
  std::vector<std::vector<Eigen::Vector3f>> corners;
  for (const render::SceneObject& object : scene.objects) corners.push_back(placedCorners(scene.models.at(object.model), object.world_T_object));
  for (std::size_t i = 0; i < corners.size(); ++i) {
    std::vector<Eigen::Vector3f> others;
    for (std::size_t j = 0; j < corners.size(); ++j)
      if (j != i) others.insert(others.end(), corners[j].begin(), corners[j].end());
    Object object{TriangleBvh(corners[i]), TriangleBvh(others), Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()};
    if (!object.alone.empty()) object.min = object.alone.nodes()[0].min, object.max = object.alone.nodes()[0].max;
    objects_.push_back(std::move(object));
  }
}

int ReferenceVisibility::addExtraModel(const render::Model& model) {
  extra_corners_.push_back(model.trianglePositions());
  return int(extra_corners_.size()) - 1;
}

std::vector<ViewVisibility> ReferenceVisibility::evaluate(const VisibilityQuery& query, std::span<const Viewpoint> viewpoints,
                                                          int supersampling) const {
  query.validate(viewpoints.size(), objects_.size());
  if (supersampling < 1 || supersampling > 16)
    throw InputError("visibility reference", "supersampling", "expected 1 to 16 samples per pixel side");
  const geometry::CameraModel camera = query.scaledCamera();
  const Object& target = objects_[std::size_t(query.target)];
  const int s = supersampling;
  const float near_plane = float(query.near_plane), far_plane = float(query.far_plane);
  std::vector<ViewVisibility> results;
  results.reserve(viewpoints.size());
  for (const Viewpoint& view : viewpoints) {
    ViewVisibility result;
    if (target.alone.empty()) {
      results.push_back(result);
      continue;
    }
    std::vector<Eigen::Vector3f> extra;
    for (const ExtraInstance& instance : view.extra) {
      if (instance.model < 0 || std::size_t(instance.model) >= extra_corners_.size())
        throw InputError("visibility query", "extra.model", std::to_string(instance.model) + " was not added as an extra model");
      const Eigen::Isometry3f pose = instance.world_T_model.cast<float>();
      for (const Eigen::Vector3f& p : extra_corners_[std::size_t(instance.model)]) extra.push_back(pose * p);
    }
    const TriangleBvh extra_bvh(extra);
    const Eigen::Isometry3d world_T_cam = view.cam_T_world.inverse();
    const Eigen::Vector3f origin = world_T_cam.translation().cast<float>();
    const Eigen::Matrix3f rotation = world_T_cam.linear().cast<float>();
    const auto [columns, rows] = targetSpans(target.min, target.max, view.cam_T_world, camera, query.near_plane, query.guard_band, s);
    long alone = 0, inside = 0, unoccluded = 0;
    for (long row = rows.begin; row < rows.end; ++row) {
      const double v = (row + 0.5) / s;  // framebuffer coordinate
      const bool row_inside = v >= 0 && v < camera.height;
      for (long column = columns.begin; column < columns.end; ++column) {
        const double u = (column + 0.5) / s;
        const Eigen::Vector3f ray_cam(float((u - 0.5 - camera.cx) / camera.fx), float((v - 0.5 - camera.cy) / camera.fy), 1.0f);
        const Eigen::Vector3f direction = rotation * ray_cam;  // its parameter is the camera-frame depth
        const float depth = target.alone.nearestHit(origin, direction, near_plane, far_plane);
        if (depth == TriangleBvh::kNoHit) continue;
        ++alone;
        if (!row_inside || u < 0 || u >= camera.width) continue;
        ++inside;
        if (target.environment.nearestHit(origin, direction, near_plane, depth) == TriangleBvh::kNoHit &&
            extra_bvh.nearestHit(origin, direction, near_plane, depth) == TriangleBvh::kNoHit)
          ++unoccluded;
      }
    }
    result.target_pixels = double(inside) / (s * s);
    if (inside > 0) {
      result.in_image = double(inside) / double(alone);
      result.unoccluded = double(unoccluded) / double(inside);
    }
    results.push_back(result);
  }
  return results;
}

}  // namespace sensable::visibility

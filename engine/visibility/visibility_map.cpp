#include "engine/visibility/visibility_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/core/error.h"
#include "engine/render/scene.h"
#include "engine/render/trajectory.h"
#include "engine/visibility/predicted_covariance.h"
#include "engine/visibility/visibility_engine.h"

namespace sensable::visibility {
namespace {

Eigen::AlignedBox3d worldBox(const render::Scene& scene, const render::SceneObject& object) {
  const render::Bounds b = scene.models[std::size_t(object.model)].bounds();
  Eigen::AlignedBox3d box;
  for (int c = 0; c < 8; ++c)
    box.extend(object.world_T_object *
               Eigen::Vector3d(c & 1 ? b.max.x() : b.min.x(), c & 2 ? b.max.y() : b.min.y(), c & 4 ? b.max.z() : b.min.z()));
  return box;
}

}  // namespace

Eigen::AlignedBox3d objectBox(const render::Scene& scene, int object) { return worldBox(scene, scene.objects.at(std::size_t(object))); }

Eigen::Vector3d objectCentre(const render::Scene& scene, int object) {
  return objectBox(scene, object).center();
}

std::string visibilityCostLayer(double torso_yaw_deg) {
  const double rounded = std::round(torso_yaw_deg);
  return "visibility_cost_yaw_" + (rounded == torso_yaw_deg ? std::to_string(long(rounded)) : std::to_string(torso_yaw_deg));
}

maps::GridMap visibilityMap(const render::Scene& scene, VisibilityEngine& engine, const CovariancePredictor& predictor,
                            const VisibilityMapOptions& o) {
  if (o.target < 0 || std::size_t(o.target) >= scene.objects.size())
    throw InputError("visibility map", "target", "no object " + std::to_string(o.target) + " in the scene");
  if (!(o.camera_height > 0) || !std::isfinite(o.camera_height))
    throw InputError("visibility map", "camera height", "must be positive and finite");
  if (!(o.cell > 0) || !std::isfinite(o.cell)) throw InputError("visibility map", "cell", "must be positive and finite");
  const Eigen::Vector3d target = objectCentre(scene, o.target);
  Eigen::AlignedBox2d area = o.area;
  if (area.isEmpty()) area = {target.head<2>() - Eigen::Vector2d(3, 3), target.head<2>() + Eigen::Vector2d(3, 3)};
  if (!area.sizes().allFinite() || area.sizes().prod() / (o.cell * o.cell) > 1e6)
    throw InputError("visibility map", "area", "must be finite and hold at most 1,000,000 cells");
  maps::GridMap map = maps::GridMap::covering(area.min(), area.max(), o.cell);
  const maps::GridGeometry& g = map.geometry();

  // Cells whose camera stands inside an object are left out.
  std::vector<Eigen::AlignedBox3d> boxes;
  for (const render::SceneObject& object : scene.objects) boxes.push_back(worldBox(scene, object));
  std::vector<maps::Cell> cells;
  std::vector<Viewpoint> views;
  for (int row = 0; row < g.rows; ++row)
    for (int col = 0; col < g.cols; ++col) {
      const Eigen::Vector2d xy = g.centre({row, col});
      const Eigen::Vector3d eye(xy.x(), xy.y(), o.camera_height);
      if (std::any_of(boxes.begin(), boxes.end(), [&](const Eigen::AlignedBox3d& b) { return b.contains(eye); })) continue;
      cells.push_back({row, col});
      Viewpoint view;
      view.cam_T_world = render::lookAt(eye, target).inverse();
      views.push_back(std::move(view));
    }

  const float none = std::numeric_limits<float>::quiet_NaN();
  VisibilityCostOptions cost = o.cost;
  cost.fov = fieldOfView(o.camera);
  for (const double yaw_deg : o.torso_yaws_deg) {
    maps::GridMap::Layer& layer = map.add(visibilityCostLayer(yaw_deg), none);
    for (const maps::Cell& c : cells) {
      const Eigen::Vector2d xy = g.centre(c);
      Eigen::Isometry3d world_T_head = Eigen::Isometry3d::Identity();  // x forward, y left, z up, turned by the torso's yaw
      world_T_head.linear() = Eigen::AngleAxisd(yaw_deg * EIGEN_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      world_T_head.translation() = Eigen::Vector3d(xy.x(), xy.y(), o.camera_height);
      layer(c.row, c.col) = float(visibilityCost(headAnglesTo(world_T_head, target), cost));
    }
  }
  maps::GridMap::Layer& occlusion = map.add(kOcclusionCostLayer, none);
  maps::GridMap::Layer& deviation = map.add(kTranslationSdLayer, none);
  VisibilityQuery query;
  query.camera = o.camera;
  query.width = o.query_width;
  query.height = o.query_height;
  query.target = o.target;
  for (std::size_t first = 0; first < views.size(); first += VisibilityEngine::kMaxBatch) {
    const std::span<const Viewpoint> batch =
        std::span(views).subspan(first, std::min(VisibilityEngine::kMaxBatch, views.size() - first));
    const std::vector<ViewVisibility> seen = engine.evaluate(query, batch);
    const std::vector<PredictedCovariance> predicted = predictor.evaluate(query, batch);
    for (std::size_t i = 0; i < batch.size(); ++i) {
      const maps::Cell c = cells[first + i];
      occlusion(c.row, c.col) = float(seen[i].target_pixels > 0 ? 1 - seen[i].unoccluded : 1);
      deviation(c.row, c.col) = float(predicted[i].translation_sd);
    }
  }
  return map;
}

}  // namespace sensable::visibility

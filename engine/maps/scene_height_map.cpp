#include "engine/maps/scene_height_map.h"

#include <cmath>

#include "engine/core/error.h"
#include "engine/render/renderer.h"
#include "engine/render/scene.h"

namespace sensable::maps {

GridMap renderHeightMap(gpu::Context& context, const render::Scene& scene, const SceneHeightOptions& o) {
  const std::string src = "height map of " + (scene.source.empty() ? std::string("scene") : scene.source);
  if (!(o.cell > 0) || !std::isfinite(o.cell)) throw InputError(src, "cell", "must be positive");
  if (!(o.z_max > o.z_min)) throw InputError(src, "z_min, z_max", "need z_max > z_min");
  if (!std::isfinite(o.time)) throw InputError(src, "time", "must be finite");
  for (const auto* names : {&o.keepout, &o.ignore})
    for (const std::string& name : *names)
      if (scene.findObject(name) < 0) throw InputError(src, name, "no such object in the scene");
  for (const auto& [name, motion] : o.motions) {
    if (scene.findObject(name) < 0) throw InputError(src, name, "no such object in the scene");
    if (!motion.velocity.allFinite() || !std::isfinite(motion.yaw_rate)) throw InputError(src, name, "motion must be finite");
  }
  GridMap map = GridMap::covering(o.min, o.max, o.cell);
  const GridGeometry& g = map.geometry();
  if (g.cols > 16384 || g.rows > 16384) throw InputError(src, "extent", "more than 16384 cells a side");

  render::Renderer renderer(context, {g.cols, g.rows, render::kRenderDepth | render::kRenderObjectId});
  std::vector<int> model_index(scene.models.size());
  for (std::size_t i = 0; i < scene.models.size(); ++i) model_index[i] = renderer.addModel(scene.models[i]);
  std::vector<render::Instance> instances;
  std::set<std::uint32_t> keepout_ids;
  for (const render::SceneObject& object : scene.objects) {
    if (o.ignore.count(object.name)) continue;
    Eigen::Isometry3d pose = object.world_T_object;
    if (const auto it = o.motions.find(object.name); it != o.motions.end()) {
      const Eigen::Vector3d origin = pose.translation();
      pose.linear() = Eigen::AngleAxisd(it->second.yaw_rate * o.time, Eigen::Vector3d::UnitZ()).toRotationMatrix() * pose.linear();
      pose.translation() = origin + it->second.velocity * o.time;
    }
    instances.push_back({model_index[std::size_t(object.model)], pose, object.id});
    if (o.keepout.count(object.name)) keepout_ids.insert(object.id);
  }
  // The grid's rows run up in y; the view's image rows run down from max_y.
  const render::TopDownView view{g.origin.x(), g.origin.y() + g.rows * g.resolution, g.resolution, o.z_min, o.z_max};
  const render::RenderResult r = renderer.render(view, instances);
  GridMap::Layer& height = map.add(kHeight, 0.0f);
  GridMap::Layer& occupancy = map.add(kOccupancy, 0.0f);
  for (int row = 0; row < g.rows; ++row)
    for (int col = 0; col < g.cols; ++col) {
      const std::size_t pixel = std::size_t(g.rows - 1 - row) * std::size_t(g.cols) + std::size_t(col);
      const float h = r.depth[pixel];
      if (h == render::RenderResult::kEmpty) continue;
      height(row, col) = h;
      if (keepout_ids.count(r.ids[pixel])) occupancy(row, col) = 1.0f;
    }
  return map;
}

}  // namespace sensable::maps

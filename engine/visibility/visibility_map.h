#pragma once
// What a walking robot's head camera would see of a target from every place on the
// floor (thesis Figs. 8.4, 8.5, 8.15): a grid map whose layers are the visibility cost
// of eqs. 8.4-8.8 for each torso yaw, the occlusion cost, and the predicted
// translation deviation of the tracker there. The camera stands `camera_height` above
// each cell and, for the last two, looks at the target's centre (the head centres it;
// whether it can is what the visibility cost says). Cells whose camera would stand
// inside an object get no values (NaN).
#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "engine/geometry/camera.h"
#include "engine/maps/grid_map.h"
#include "engine/visibility/view_measures.h"

namespace sensable::render {
struct Scene;
}

namespace sensable::visibility {

class VisibilityEngine;
class CovariancePredictor;

struct VisibilityMapOptions {
  int target = 0;              // index into the scene's objects
  double camera_height = 1.4;  // metres above the floor (HRP-2's head)
  double cell = 0.1;           // metres
  // The floor area; empty: 3 m around the target each way.
  Eigen::AlignedBox2d area;
  std::vector<double> torso_yaws_deg = {0, 90, 180, 270};
  geometry::CameraModel camera{640, 480, 640, 640, 319.5, 239.5, {}};  // the head camera (Flea2 behind 4.8 mm)
  int query_width = 160, query_height = 120;  // the occlusion query's resolution
  VisibilityCostOptions cost;  // its field of view is the camera's
};

// Layer names.
std::string visibilityCostLayer(double torso_yaw_deg);  // "visibility_cost_yaw_90"
inline constexpr const char* kOcclusionCostLayer = "occlusion_cost";  // 1 - unoccluded fraction; 1 where the target is not seen
inline constexpr const char* kTranslationSdLayer = "translation_sd";  // metres, worst direction; +inf where unconstrained

// An object's bounds in the world frame (the box around its model's moved corners).
Eigen::AlignedBox3d objectBox(const render::Scene& scene, int object);
// The centre of an object's bounds in the world frame: where the head camera aims.
Eigen::Vector3d objectCentre(const render::Scene& scene, int object);

// `engine` and `predictor` must have been made for `scene`. Throws InputError for a
// target not in the scene, a height or cell that is not positive and finite, or an
// area of more than 1,000,000 cells.
maps::GridMap visibilityMap(const render::Scene& scene, VisibilityEngine& engine, const CovariancePredictor& predictor,
                            const VisibilityMapOptions& options);

}  // namespace sensable::visibility

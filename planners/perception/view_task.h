#pragma once
// What a walking robot must keep seeing (thesis ch. 8), and the cost terms that plan
// for it: the target is an object of the scene, the head camera is the robot's
// (`camera_height`, `head` in its file) with HRP-2's 53 x 41 degree view, and the
// terms are made fresh for each plan so that no cache carries from one to the next.
//
// - visibility (§8.2): VisibilityCost on the robot's head limits, aimed at `aim`;
//   with `low_cost_on_target`, steps landing on the target's footprint cost nothing
//   (§8.4.2: the stairs being climbed).
// - occlusion (§8.5): OcclusionCost from the GPU visibility engine.
// - covariance (beyond the thesis): CovarianceCost on the tracker's predicted
//   translation deviation, full cost at `covariance_limit`.
#include <Eigen/Geometry>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/geometry/camera.h"
#include "engine/maps/timed_map.h"
#include "planners/footstep/cost_term.h"
#include "planners/footstep/footstep_types.h"
#include "planners/perception/view_terms.h"
#include "robots/robot_model.h"

namespace sensable::gpu {
class Context;
}
namespace sensable::render {
struct Scene;
}
namespace sensable::visibility {
class VisibilityEngine;
class CovariancePredictor;
}

namespace sensable::planners {

// One step's view, as the terms would charge it.
struct StepView {
  double visibility = 0, occlusion = 0, covariance = 0;
};

class ViewCosts {
 public:
  // `scene` must outlive this. Throws InputError naming `source` and view.target for
  // a target not in the scene, and the robot's file and field for a missing camera
  // height or head.
  ViewCosts(gpu::Context& context, const render::Scene& scene, const ViewTask& task, const robots::RobotModel& robot,
            const std::string& source);
  ~ViewCosts();
  ViewCosts(const ViewCosts&) = delete;
  ViewCosts& operator=(const ViewCosts&) = delete;

  // Fresh terms, empty caches.
  CostTerms terms(const std::vector<ViewTerm>& kinds) const;
  // What every measure charges each step of `steps`, walked from `start`.
  std::vector<StepView> along(const Stance& start, const std::vector<PlannedStep>& steps, const maps::TimedMap& map) const;
  // Why no place the robot can walk to (the goal's Dijkstra grid, `reachable`) lets
  // the camera see the target, or nullopt when some place does: the head cannot
  // look that far up or down from anywhere, or the scene hides the target from
  // everywhere (with `occlusion`).
  std::optional<std::string> unseenFromEverywhere(const maps::TimedMap& map, const Goal& goal, bool occlusion) const;

  const Eigen::Vector3d& aim() const { return aim_; }
  int target() const { return target_; }
  // The head camera the terms imagine (and the closed loop renders): HRP-2's field of
  // view at query_width x query_height.
  const geometry::CameraModel& camera() const { return camera_; }
  const robots::RobotModel& robot() const { return robot_; }

 private:
  const render::Scene& scene_;
  ViewTask task_;
  robots::RobotModel robot_;
  int target_ = -1;
  Eigen::Vector3d aim_;
  geometry::CameraModel camera_;
  std::vector<maps::Polygon> footprint_;
  std::unique_ptr<visibility::VisibilityEngine> engine_;
  std::unique_ptr<visibility::CovariancePredictor> predictor_;
};

}  // namespace sensable::planners

#include "planners/perception/view_task.h"

#include <cmath>

#include "engine/core/error.h"
#include "engine/render/scene.h"
#include "engine/visibility/predicted_covariance.h"
#include "engine/visibility/visibility_engine.h"
#include "engine/visibility/visibility_map.h"
#include "planners/footstep/heuristic.h"
#include "planners/footstep/visibility_cost.h"
#include "planners/perception/torso_view_cost.h"

namespace sensable::planners {
namespace {

// HRP-2's Flea2 behind 4.8 mm (thesis §8.2): 53.13 x 41.11 degrees at 640 x 480.
geometry::CameraModel headCamera() {
  geometry::CameraModel c;
  c.width = 640, c.height = 480;
  c.fx = c.fy = 640;
  c.cx = 319.5, c.cy = 239.5;
  return c;
}

}  // namespace

ViewCosts::ViewCosts(gpu::Context& context, const render::Scene& scene, const ViewTask& task, const robots::RobotModel& robot,
                     const std::string& source)
    : scene_(scene), task_(task), robot_(robot), camera_(headCamera()) {
  target_ = scene.findObject(task.target);
  if (target_ < 0) throw InputError(source, "view.target", "'" + task.target + "' is not an object of " + scene.source);
  robot.cameraHeight("perception-aware planning");
  robot.headModel("perception-aware planning");
  const Eigen::AlignedBox3d box = visibility::objectBox(scene, target_);
  aim_ = task.aim.value_or(box.center());
  if (!aim_.allFinite()) throw InputError(source, "view.aim", "must be finite");
  if (task.query_width < 16 || task.query_height < 16 || task.query_width > 1024 || task.query_height > 1024)
    throw InputError(source, "view.query_size", "must be 16 to 1024 pixels each way");
  if (!(task.covariance_limit > 0) || !std::isfinite(task.covariance_limit))
    throw InputError(source, "view.covariance_limit", "must be a positive number of metres");
  if (task.low_cost_on_target) {
    const Eigen::Vector2d lo = box.min().head<2>(), hi = box.max().head<2>();
    footprint_ = {{lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}}};
  }
  engine_ = std::make_unique<visibility::VisibilityEngine>(context, scene);
  predictor_ = std::make_unique<visibility::CovariancePredictor>(scene);
}

ViewCosts::~ViewCosts() = default;

CostTerms ViewCosts::terms(const std::vector<ViewTerm>& kinds) const {
  visibility::VisibilityQuery query;
  query.camera = camera_;
  query.width = task_.query_width, query.height = task_.query_height;
  query.target = target_;
  TorsoViewOptions torso;
  torso.camera_height = *robot_.camera_height;
  CostTerms out;
  for (ViewTerm kind : kinds) switch (kind) {
      case ViewTerm::Visibility: {
        VisibilityCostOptions o;
        o.camera_height = *robot_.camera_height;
        o.cost.limits = robot_.head->limits;
        o.cost.fov = visibility::fieldOfView(camera_);
        o.low_cost_regions = footprint_;
        out.push_back(std::make_shared<VisibilityCost>(aim_, o));
        break;
      }
      case ViewTerm::Occlusion: out.push_back(std::make_shared<OcclusionCost>(*engine_, query, aim_, torso)); break;
      case ViewTerm::Covariance:
        out.push_back(std::make_shared<CovarianceCost>(*predictor_, query, aim_, task_.covariance_limit, torso));
        break;
    }
  return out;
}

std::vector<StepView> ViewCosts::along(const Stance& start, const std::vector<PlannedStep>& steps, const maps::TimedMap& map) const {
  const CostTerms measures = terms({ViewTerm::Visibility, ViewTerm::Occlusion, ViewTerm::Covariance});
  std::vector<StepPair> pairs;
  Foothold stance = start.stanceFoot();
  for (const PlannedStep& s : steps) pairs.push_back({stance, s.foothold}), stance = s.foothold;
  for (const auto& term : measures) term->prepare(pairs);
  std::vector<StepView> out;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const maps::MapAtTime at = map.at(steps[i].start_time + steps[i].duration);
    out.push_back({measures[0]->cost(pairs[i].stance, pairs[i].step, at), measures[1]->cost(pairs[i].stance, pairs[i].step, at),
                   measures[2]->cost(pairs[i].stance, pairs[i].step, at)});
  }
  return out;
}

std::optional<std::string> ViewCosts::unseenFromEverywhere(const maps::TimedMap& map, const Goal& goal, bool occlusion) const {
  // The goal's grid tells the places the robot can walk to; facing the target, only
  // the pitch limits what the head can centre.
  const Heuristic reachable(map, goal, StepProgress{}, TerrainLimits{robot_.leg_clearance, robot_.max_step_up, robot_.max_step_down},
                            HeuristicOptions{});
  const maps::GridGeometry& grid = reachable.grid();
  const auto visibility = std::static_pointer_cast<const VisibilityCost>(terms({ViewTerm::Visibility}).front());
  std::optional<Eigen::MatrixXf> hidden;
  if (occlusion) hidden = terms({ViewTerm::Occlusion}).front()->torsoCostBounds(grid, map.terrain());
  int places = 0, in_view = 0;
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c) {
      const Eigen::Vector2d at = grid.centre({r, c});
      if (!std::isfinite(reachable.distance(at))) continue;
      ++places;
      const double ground = map.terrain().at(maps::kHeight, at).value_or(0.0f);
      const double facing = std::atan2(aim_.y() - at.y(), aim_.x() - at.x());
      const bool seen = visibility->torsoCost({at.x(), at.y(), facing}, ground) < 10 && (!hidden || (*hidden)(r, c) < 10);
      in_view += seen;
    }
  if (in_view > 0) return std::nullopt;
  return "the target '" + task_.target + "' is out of view from all " + std::to_string(places) + " places the robot can walk to (" +
         (occlusion ? "beyond the head's pitch limits or hidden by the scene" : "beyond the head's pitch limits") + ")";
}

}  // namespace sensable::planners

#pragma once
// How well the edge tracker could fix the target's pose from a viewpoint (beyond the
// thesis; §6.7 discusses edge-orientation diversity): the tracker's control nodes are
// placed on the target's edges as the tracker places them, the hidden ones are left
// out by casting a ray to each through the scene, and the node Jacobians (eqs.
// 6.3-6.5) give the information matrix sum(J^T J) / sigma^2 of one Gauss-Newton
// step. Its inverse is the pose covariance the fit would have with that many nodes
// of pixel noise sigma. Nodes whose edge search would cross the outline of a surface
// in front of them are left out too, as the tracker leaves them out next to its known
// occluders (track/occluder_outline.h). On the CPU, a batch spread over the cores: the nodes and their
// rays are the tracker's own, so the answer is the tracker's and not an image pass's.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <limits>
#include <span>
#include <vector>

#include "engine/geometry/camera.h"
#include "engine/render/edge_model.h"
#include "engine/track/control_nodes.h"
#include "engine/track/edge_search.h"
#include "engine/track/occluder_outline.h"
#include "engine/visibility/triangle_bvh.h"
#include "engine/visibility/visibility.h"

namespace sensable::render {
struct Scene;
}

namespace sensable::visibility {

struct CovarianceOptions {
  track::NodeOptions nodes;  // spacing, margin and the hidden-line tolerance, as the tracker's
  double search_cutoff = track::EdgeSearchOptions{}.cutoff;  // pixels each way along a node's normal
  double pixel_sigma = 1.0;  // the edge search's noise along the normal, pixels
  // The target-frame point whose displacement the translation deviations describe
  // (CovariancePredictor: the centre of the model's bounds).
  Eigen::Vector3d reference_point = Eigen::Vector3d::Zero();
  double near_plane = 0.05;
};

struct PredictedCovariance {
  int visible_nodes = 0;
  // Standard deviations in the worst direction (the square root of the largest
  // eigenvalue of the 3x3 block): the reference point's displacement in metres and the
  // rotation in radians, both in the camera frame. Infinite when the nodes leave that
  // part unconstrained; a can's spin about its own axis leaves only the rotation so.
  double translation_sd = std::numeric_limits<double>::infinity();
  double rotation_sd = std::numeric_limits<double>::infinity();
  // The root of the 3x3 translation block's trace: the expected size of the
  // translation error, all directions together (metres).
  double translation_rms = std::numeric_limits<double>::infinity();
  double log_det_information = -std::numeric_limits<double>::infinity();  // -inf when any motion is unconstrained
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();  // (v, w) order
};

// `camera`: the pinhole part is used. `scene` and `extra` hold every surface that can
// hide a node, the target's own included, in the world frame; `outlines`, those of
// the other surfaces (CovariancePredictor makes them).
PredictedCovariance predictCovariance(const geometry::CameraModel& camera, const render::EdgeModel& edges,
                                      const Eigen::Isometry3d& cam_T_world, const Eigen::Isometry3d& world_T_target,
                                      const TriangleBvh& scene, const CovarianceOptions& options = {},
                                      const TriangleBvh& extra = TriangleBvh(), std::span<const track::OccluderOutline> outlines = {});

// The prediction for the viewpoints of a visibility query (visibility.h): the query's
// target, seen by its camera at full resolution (the tracker's), with each viewpoint's
// extra instances hiding nodes too.
class CovariancePredictor {
 public:
  explicit CovariancePredictor(const render::Scene& scene, const CovarianceOptions& options = {});
  // A model viewpoints may place as ExtraInstance::model, in the same order as the
  // visibility engine's; returns its index.
  int addExtraModel(const render::Model& model);
  // Throws InputError as VisibilityQuery::validate does, or for an extra model not added.
  std::vector<PredictedCovariance> evaluate(const VisibilityQuery& query, std::span<const Viewpoint> viewpoints) const;

 private:
  CovarianceOptions options_;
  std::vector<render::EdgeModel> edges_;  // per scene object
  std::vector<Eigen::Isometry3d> world_T_object_;
  std::vector<Eigen::AlignedBox3d> object_boxes_;  // model frame
  TriangleBvh scene_;
  std::vector<std::vector<Eigen::Vector3f>> extra_corners_;
  std::vector<Eigen::AlignedBox3d> extra_boxes_;
};

}  // namespace sensable::visibility

#pragma once
// How well the edge tracker could fix the target's pose from a viewpoint (beyond the
// thesis; §6.7 discusses edge-orientation diversity): the tracker's control nodes are
// placed on the target's edges as the tracker places them, the hidden ones are left
// out by casting a ray to each through the scene, and the node Jacobians (eqs.
// 6.3-6.5) give the information matrix sum(J^T J) / sigma^2 of one Gauss-Newton
// step. Its inverse is the pose covariance the fit would have with that many nodes
// of pixel noise sigma. CPU only.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <limits>

#include "engine/geometry/camera.h"
#include "engine/render/edge_model.h"
#include "engine/track/control_nodes.h"
#include "engine/visibility/triangle_bvh.h"

namespace sensable::visibility {

struct CovarianceOptions {
  track::NodeOptions nodes;  // spacing, margin and the hidden-line tolerance, as the tracker's
  double pixel_sigma = 1.0;  // the edge search's noise along the normal, pixels
  double near_plane = 0.05;
};

struct PredictedCovariance {
  int visible_nodes = 0;
  // Standard deviations in the worst direction (the square root of the largest
  // eigenvalue of the 3x3 block): translation in metres, rotation in radians, both
  // in the camera frame. Infinite when the nodes leave a motion unconstrained.
  double translation_sd = std::numeric_limits<double>::infinity();
  double rotation_sd = std::numeric_limits<double>::infinity();
  double log_det_information = -std::numeric_limits<double>::infinity();
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();  // (v, w) order
};

// `camera`: the pinhole part is used. `scene` holds every surface that can hide a
// node, the target's own included, in the world frame.
PredictedCovariance predictCovariance(const geometry::CameraModel& camera, const render::EdgeModel& edges,
                                      const Eigen::Isometry3d& cam_T_world, const Eigen::Isometry3d& world_T_target,
                                      const TriangleBvh& scene, const CovarianceOptions& options = {});

}  // namespace sensable::visibility

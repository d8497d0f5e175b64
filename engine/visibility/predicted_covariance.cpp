#include "engine/visibility/predicted_covariance.h"

#include <Eigen/Eigenvalues>

#include <cmath>

#include "engine/track/jacobian.h"

namespace sensable::visibility {
namespace {

// The square root of the largest eigenvalue of a symmetric 3x3 covariance block.
double worstDeviation(const Eigen::Matrix3d& block) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(block, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, solver.eigenvalues().maxCoeff()));
}

}  // namespace

PredictedCovariance predictCovariance(const geometry::CameraModel& camera, const render::EdgeModel& edges,
                                      const Eigen::Isometry3d& cam_T_world, const Eigen::Isometry3d& world_T_target,
                                      const TriangleBvh& scene, const CovarianceOptions& options) {
  const Eigen::Isometry3d cam_T_obj = cam_T_world * world_T_target;
  std::vector<track::ControlNode> nodes;
  track::placeNodes(camera, edges.edgesAt(cam_T_obj), cam_T_obj, 0, options.nodes, nodes);
  const Eigen::Isometry3d world_T_cam = cam_T_world.inverse();
  const Eigen::Vector3f eye = world_T_cam.translation().cast<float>();
  const Eigen::Matrix3f rotation = world_T_cam.linear().cast<float>();
  PredictedCovariance result;
  const double weight = 1.0 / (options.pixel_sigma * options.pixel_sigma);
  for (const track::ControlNode& node : nodes) {
    const Eigen::Vector3d p = cam_T_obj * node.point;
    if (!(p.z() > options.near_plane)) continue;
    // A ray with camera z = 1, so that its parameter is depth: hidden when a surface
    // is nearer than the node by more than the tracker's tolerance.
    const Eigen::Vector3f direction = rotation * (p / p.z()).cast<float>();
    const float limit = float(p.z() * (1 - options.nodes.depth_tolerance));
    if (scene.anyHit(eye, direction, float(options.near_plane), limit)) continue;
    const geometry::Vector6d j = track::nodeJacobian(camera, cam_T_obj, node.point, node.normal, track::MotionFrame::Camera);
    result.information += weight * j * j.transpose();
    ++result.visible_nodes;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> solver(result.information);
  const double smallest = solver.eigenvalues().minCoeff(), largest = solver.eigenvalues().maxCoeff();
  // Rank-deficient (fewer than six independent constraints, or a motion the edges
  // cannot see): the deviations stay infinite.
  if (!(smallest > 1e-12 * std::max(largest, 1.0))) return result;
  result.log_det_information = solver.eigenvalues().array().log().sum();
  const Eigen::Matrix<double, 6, 6> covariance = solver.eigenvectors() * solver.eigenvalues().cwiseInverse().asDiagonal() *
                                                 solver.eigenvectors().transpose();
  result.translation_sd = worstDeviation(covariance.topLeftCorner<3, 3>());
  result.rotation_sd = worstDeviation(covariance.bottomRightCorner<3, 3>());
  return result;
}

}  // namespace sensable::visibility

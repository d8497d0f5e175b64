#include "engine/visibility/predicted_covariance.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

#include "engine/core/parallel_for.h"
#include "engine/render/scene.h"
#include "engine/track/jacobian.h"
#include "engine/visibility/view_geometry.h"

namespace sensable::visibility {
namespace {

Eigen::AlignedBox3d modelBox(const render::Model& model) {
  const render::Bounds bounds = model.bounds();
  return {bounds.min.cast<double>(), bounds.max.cast<double>()};
}

// The square root of the largest eigenvalue of a symmetric 3x3 covariance block.
double worstDeviation(const Eigen::Matrix3d& block) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(block, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, solver.eigenvalues().maxCoeff()));
}

}  // namespace

PredictedCovariance predictCovariance(const geometry::CameraModel& camera, const render::EdgeModel& edges,
                                      const Eigen::Isometry3d& cam_T_world, const Eigen::Isometry3d& world_T_target,
                                      const TriangleBvh& scene, const CovarianceOptions& options, const TriangleBvh& extra,
                                      std::span<const track::OccluderOutline> outlines) {
  const Eigen::Isometry3d cam_T_obj = cam_T_world * world_T_target;
  std::vector<track::ControlNode> nodes;
  track::placeNodes(camera, edges.edgesAt(cam_T_obj), cam_T_obj, 0, options.nodes, nodes);
  track::dropNodesNearOutlines(outlines, options.search_cutoff, nodes);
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
    if (scene.anyHit(eye, direction, float(options.near_plane), limit) || extra.anyHit(eye, direction, float(options.near_plane), limit))
      continue;
    const geometry::Vector6d j = track::nodeJacobian(camera, cam_T_obj, node.point, node.normal, track::MotionFrame::Camera);
    result.information += weight * j * j.transpose();
    ++result.visible_nodes;
  }
  // The twist about the reference point (its velocity v + w x c, then w) instead of the
  // camera centre: its translation part is that point's displacement, and a symmetry
  // of the target about an axis through it, such as a can's, is a pure rotation.
  const Eigen::Vector3d c = cam_T_obj * options.reference_point;
  Eigen::Matrix<double, 6, 6> to_camera = Eigen::Matrix<double, 6, 6>::Identity();  // (v_c, w) -> (v, w): v = v_c + c x w
  to_camera.topRightCorner<3, 3>() << 0, -c.z(), c.y(), c.z(), 0, -c.x(), -c.y(), c.x(), 0;
  const Eigen::Matrix<double, 6, 6> information = to_camera.transpose() * result.information * to_camera;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> solver(information);
  const Eigen::Matrix<double, 6, 1> values = solver.eigenvalues();
  const double floor = 1e-12 * std::max(values.maxCoeff(), 1.0);
  // Motions the nodes cannot see (eigenvalues at the floor) leave the part they move
  // unconstrained; the rest is inverted on the constrained directions alone.
  bool translation_free = false, rotation_free = false;
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 0; i < 6; ++i) {
    const Eigen::Matrix<double, 6, 1> direction = solver.eigenvectors().col(i);
    if (values[i] > floor) {
      covariance += direction * direction.transpose() / values[i];
      continue;
    }
    translation_free |= direction.head<3>().norm() > 1e-3;
    rotation_free |= direction.tail<3>().norm() > 1e-3;
  }
  if (values.minCoeff() > floor) result.log_det_information = values.array().log().sum();
  if (!translation_free) {
    result.translation_sd = worstDeviation(covariance.topLeftCorner<3, 3>());
    result.translation_rms = std::sqrt(std::max(0.0, covariance.topLeftCorner<3, 3>().trace()));
  }
  if (!rotation_free) result.rotation_sd = worstDeviation(covariance.bottomRightCorner<3, 3>());
  return result;
}

CovariancePredictor::CovariancePredictor(const render::Scene& scene, const CovarianceOptions& options) : options_(options) {
  std::vector<Eigen::Vector3f> all;
  for (const render::SceneObject& object : scene.objects) {
    const render::Model& model = scene.models[std::size_t(object.model)];
    edges_.push_back(render::EdgeModel::build(model));
    object_boxes_.push_back(modelBox(model));
    world_T_object_.push_back(object.world_T_object);
    const std::vector<Eigen::Vector3f> corners = placedCorners(model, object.world_T_object);
    all.insert(all.end(), corners.begin(), corners.end());
  }
  scene_ = TriangleBvh(all);
}

int CovariancePredictor::addExtraModel(const render::Model& model) {
  extra_corners_.push_back(model.trianglePositions());
  extra_boxes_.push_back(modelBox(model));
  return int(extra_corners_.size()) - 1;
}

std::vector<PredictedCovariance> CovariancePredictor::evaluate(const VisibilityQuery& query, std::span<const Viewpoint> viewpoints) const {
  query.validate(viewpoints.size(), edges_.size());
  for (const Viewpoint& view : viewpoints) checkExtraModels(view, extra_corners_.size());
  CovarianceOptions options = options_;
  options.near_plane = query.near_plane;
  options.reference_point = object_boxes_[std::size_t(query.target)].center();
  std::vector<PredictedCovariance> results(viewpoints.size());
  const std::size_t target = std::size_t(query.target);
  parallelFor(viewpoints.size(), [&](std::size_t i) {
    const Viewpoint& view = viewpoints[i];
    std::vector<Eigen::Vector3f> extra;
    appendExtraCorners(view, extra_corners_, extra);
    std::vector<track::OccluderOutline> outlines;
    const auto add = [&](const Eigen::AlignedBox3d& box, const Eigen::Isometry3d& world_T_box) {
      if (std::optional<track::OccluderOutline> o = track::boxOutline(query.camera, box, view.cam_T_world * world_T_box, query.near_plane))
        outlines.push_back(std::move(*o));
    };
    for (std::size_t j = 0; j < edges_.size(); ++j)
      if (j != target) add(object_boxes_[j], world_T_object_[j]);
    for (const ExtraInstance& instance : view.extra) add(extra_boxes_[std::size_t(instance.model)], instance.world_T_model);
    results[i] = predictCovariance(query.camera, edges_[target], view.cam_T_world, world_T_object_[target], scene_, options,
                                   TriangleBvh(extra), outlines);
  });
  return results;
}

}  // namespace sensable::visibility

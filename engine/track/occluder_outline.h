#pragma once
// Where a known occluder's outline would mislead the edge search. A control node next
// to a surface in front of its object finds that surface's outline among its edge
// hypotheses, and the fit cannot tell it from the object's edge: behind a robot's
// forearm, such nodes biased fits by centimetres while the hidden ones, left out by
// the hidden-line test, did no harm. The tracker leaves out a node whose search
// segment crosses a known occluder's outline in front of it, and the predicted
// covariance (engine/visibility) leaves out the same nodes.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <span>
#include <vector>

#include "engine/geometry/camera.h"

namespace sensable::track {

struct ControlNode;

// The image outline of a box: the convex hull of its part beyond the near plane,
// projected (pixels, the camera's pinhole part), with each hull corner's depth.
// Exact for a box-shaped link; the hull of a model's bounds otherwise.
struct OccluderOutline {
  std::vector<Eigen::Vector2d> hull;  // counter-clockwise or clockwise, as the hull comes
  std::vector<double> depth;          // camera-frame z per hull corner
};

// None when no part of the box lies beyond the near plane.
std::optional<OccluderOutline> boxOutline(const geometry::CameraModel& camera, const Eigen::AlignedBox3d& box,
                                          const Eigen::Isometry3d& cam_T_box, double near_plane);

// Whether the segment from a to b crosses the outline at a point nearer than `depth`
// (the outline's depth interpolated along its edge, in inverse depth as perspective has it).
bool crossesInFront(const OccluderOutline& outline, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double depth);

// Removes the nodes whose search segment, `cutoff` pixels each way along the normal,
// crosses one of the outlines in front of the node.
void dropNodesNearOutlines(std::span<const OccluderOutline> outlines, double cutoff, std::vector<ControlNode>& nodes);

}  // namespace sensable::track

#pragma once
// Control nodes (thesis §6.2, §6.6): points placed evenly in image space along the
// projected model edges, each with its model point, its pixel, its depth and the
// edge's image normal. Which of them are visible is the edge search's hidden-line
// test against a depth render of every tracked object (edge_search.h).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

#include "engine/geometry/camera.h"
#include "engine/render/edge_model.h"

namespace sensable::track {

struct ControlNode {
  int object = 0;
  int edge = 0;            // index into the edge list it was placed on
  Eigen::Vector3d point;   // object frame
  Eigen::Vector3d direction;  // of its edge, object frame, unit
  Eigen::Vector2d pixel;   // undistorted image
  Eigen::Vector2d normal;  // unit, perpendicular to the projected edge
  double depth = 0;        // camera-frame z of the point
};

struct NodeOptions {
  double spacing = 10;           // pixels between nodes along an edge
  double margin = 2;             // pixels kept clear of the image border
  double depth_tolerance = 0.01;  // relative: a node is hidden when a surface is nearer by more (the edge search's test)
  // That test casts rays at the objects' triangles when they have at most this many
  // together, and reads a depth render otherwise: on lavapipe a raster pass costs
  // about 0.8 ms whatever it draws, while rays cost per triangle.
  int raycast_triangles = 256;
};

// Appends the nodes of one object's edges at cam_T_obj that project into the image
// (through `camera`'s pinhole part), hidden or not.
void placeNodes(const geometry::CameraModel& camera, const std::vector<render::ModelEdge>& edges,
                const Eigen::Isometry3d& cam_T_obj, int object, const NodeOptions& options, std::vector<ControlNode>& nodes);

// Moves nodes to new poses (cam_T_obj per object; `camera` without distortion, that of
// the undistorted images): each keeps its model point, and
// takes that point's new pixel and depth and the normal of its edge's new projection.
// Nodes that leave the image (by options.margin), pass behind the camera or whose edge
// turns end-on are dropped. Within a frame this keeps the nodes, and so the hidden-line
// test, of the first outer iteration, as ViSP keeps its moving-edge sites.
void reprojectNodes(const geometry::CameraModel& camera, const std::vector<Eigen::Isometry3d>& cam_T_obj, const NodeOptions& options,
                    std::vector<ControlNode>& nodes);

}  // namespace sensable::track

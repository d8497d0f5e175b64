#pragma once
// The edges a model-based tracker can follow (thesis §6.6): edges between faces
// whose normals differ by more than a crease angle, boundary edges, the explicit
// segments of the model, and, for curved surfaces, the silhouette at the current pose
// (where a front-facing facet meets a back-facing one). Facet edges of a curved
// surface are never creases, so a tessellated cylinder gives its rims and its two
// silhouette lines, not its tessellation.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

#include "engine/render/model.h"

namespace sensable::render {

enum class EdgeKind { Crease, Boundary, Segment, Silhouette };
const char* edgeKindName(EdgeKind kind);

struct ModelEdge {
  Eigen::Vector3f a, b;  // model frame
  EdgeKind kind = EdgeKind::Crease;
  // Outward normals of the faces meeting at the edge (one for boundaries, none for
  // segments): an edge can only be seen when one of them faces the camera.
  std::vector<Eigen::Vector3f> face_normals;
  int node = -1;  // the part it belongs to
  float length() const { return (b - a).norm(); }
};

struct EdgeModelOptions {
  double crease_angle_deg = 20;
  // Edges shorter than mean - short_edge_sigmas * standard deviation of all edge
  // lengths are dropped (explicit segments are kept).
  double short_edge_sigmas = 2.5;
};

class EdgeModel {
 public:
  static EdgeModel build(const Model& model, const EdgeModelOptions& options = {});

  // The view-independent edges: creases, boundaries and segments.
  const std::vector<ModelEdge>& edges() const { return edges_; }
  // Silhouette edges of the curved surfaces seen from pose cam_T_obj.
  std::vector<ModelEdge> silhouettes(const Eigen::Isometry3d& cam_T_obj) const;
  // edges() followed by silhouettes(cam_T_obj).
  std::vector<ModelEdge> edgesAt(const Eigen::Isometry3d& cam_T_obj) const;

 private:
  std::vector<ModelEdge> edges_;
  std::vector<ModelEdge> silhouette_candidates_;  // facet edges of curved surfaces, two face normals each
};

}  // namespace sensable::render

#include "engine/track/control_nodes.h"

#include <cmath>

#include "engine/geometry/projection.h"

namespace sensable::track {

void placeNodes(const geometry::CameraModel& camera, const std::vector<render::ModelEdge>& edges,
                const Eigen::Isometry3d& cam_T_obj, int object, const NodeOptions& options, std::vector<ControlNode>& nodes) {
  const double near_z = 1e-3;
  for (std::size_t edge_index = 0; edge_index < edges.size(); ++edge_index) {
    const render::ModelEdge& e = edges[edge_index];
    const Eigen::Vector3d a = e.a.cast<double>(), b = e.b.cast<double>();
    const Eigen::Vector3d ca = cam_T_obj * a, cb = cam_T_obj * b;
    if (ca.z() < near_z || cb.z() < near_z) continue;  // edges crossing behind the camera are left out
    const Eigen::Vector2d pa = geometry::projectToPixel(camera, ca), pb = geometry::projectToPixel(camera, cb);
    const Eigen::Vector2d along = pb - pa;
    const double length = along.norm();
    if (length < options.spacing) continue;
    const Eigen::Vector2d normal(-along.y() / length, along.x() / length);
    const int count = int(std::floor(length / options.spacing));
    for (int i = 0; i < count; ++i) {
      const double t = (i + 0.5) / count;  // image-space parameter
      // The 3D point under that image point: perspective-correct interpolation.
      const double s = t * ca.z() / ((1 - t) * cb.z() + t * ca.z());
      const Eigen::Vector3d point = a + s * (b - a), in_camera = cam_T_obj * point;
      const Eigen::Vector2d pixel = geometry::projectToPixel(camera, in_camera);
      if (pixel.x() < options.margin || pixel.y() < options.margin || pixel.x() > camera.width - 1 - options.margin ||
          pixel.y() > camera.height - 1 - options.margin)
        continue;
      nodes.push_back({object, int(edge_index), point, (b - a).normalized(), pixel, normal, in_camera.z()});
    }
  }
}

void reprojectNodes(const geometry::CameraModel& camera, const std::vector<Eigen::Isometry3d>& cam_T_obj, const NodeOptions& options,
                    std::vector<ControlNode>& nodes) {
  const double near_z = 1e-3;
  std::size_t kept = 0;
  for (ControlNode& n : nodes) {
    const Eigen::Isometry3d& pose = cam_T_obj.at(std::size_t(n.object));
    const Eigen::Vector3d p = pose * n.point, d = pose.linear() * n.direction;
    if (p.z() < near_z) continue;
    // The image tangent of the projected edge at the point: the derivative of the
    // pinhole projection along d.
    const Eigen::Vector2d tangent(camera.fx * (d.x() * p.z() - p.x() * d.z()), camera.fy * (d.y() * p.z() - p.y() * d.z()));
    const double length = tangent.norm();
    if (!(length > 1e-9 * p.z() * p.z() * std::max(camera.fx, camera.fy))) continue;
    const Eigen::Vector2d pixel = geometry::projectToPixel(camera, p);
    if (pixel.x() < options.margin || pixel.y() < options.margin || pixel.x() > camera.width - 1 - options.margin ||
        pixel.y() > camera.height - 1 - options.margin)
      continue;
    n.pixel = pixel;
    n.normal = Eigen::Vector2d(-tangent.y() / length, tangent.x() / length);
    n.depth = p.z();
    nodes[kept++] = n;
  }
  nodes.resize(kept);
}

}  // namespace sensable::track

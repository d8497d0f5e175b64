#pragma once
// Geometry shared by the visibility methods: the scene's triangles in the world frame,
// a viewpoint's extra instances placed, and the region of the (guard-banded) image
// plane a target's projection can reach. Image-plane positions are framebuffer
// coordinates: pixel i spans [i, i + 1), so OpenCV's pixel centre c lies at c + 0.5.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <span>
#include <vector>

#include "engine/visibility/visibility.h"

namespace sensable::render {
struct Model;
struct Scene;
}

namespace sensable::visibility {

// Three corners per triangle, moved by world_T_model.
std::vector<Eigen::Vector3f> placedCorners(const render::Model& model, const Eigen::Isometry3d& world_T_model);
// Each scene object's triangles in the world frame, in the scene's order.
std::vector<std::vector<Eigen::Vector3f>> objectCorners(const render::Scene& scene);
// Throws InputError for an extra instance whose model is not among the first
// `extra_models` added.
void checkExtraModels(const Viewpoint& view, std::size_t extra_models);
// Appends the world-frame corners of the viewpoint's extra instances, the models being
// those of `extra_models` (model frame). Throws InputError for a model not among them.
void appendExtraCorners(const Viewpoint& view, const std::vector<std::vector<Eigen::Vector3f>>& extra_models,
                        std::vector<Eigen::Vector3f>& corners);

// For a closed triangle soup, +1 or -1 per triangle: +1 where it is wound
// counter-clockwise seen from outside. Closed: every edge, matched by its corners'
// positions, is met as often in one direction as in the other; the outside is found
// per connected part, from the sign of the volume it encloses. Empty for an open soup
// (an edge with a T-junction does not match) or a part that encloses no volume. A ray
// from outside meets a closed surface's front faces first, so its back faces may be
// left out.
std::vector<signed char> outwardWinding(const std::vector<Eigen::Vector3f>& corners);

// A rectangle of the image plane, framebuffer coordinates, half open.
struct PlaneRegion {
  double u0 = 0, v0 = 0, u1 = 0, v1 = 0;
  bool empty() const { return !(u1 > u0 && v1 > v0); }
};

PlaneRegion intersection(const PlaneRegion& a, const PlaneRegion& b);
// The image grown by guard_band of its size on every side.
PlaneRegion extendedPlane(const geometry::CameraModel& camera, double guard_band);
// The bounds of the projections of camera-frame `points`, clipped to `plane`; the
// whole plane when a point is not beyond the near plane (its projection is unbounded).
PlaneRegion projectedRegion(std::span<const Eigen::Vector3f> points_cam, const geometry::CameraModel& camera, double near_plane,
                            const PlaneRegion& plane);

}  // namespace sensable::visibility

#pragma once
// Camera-frame triangles as the visibility ray pass tests them. A ray through the
// camera centre meets a triangle where its pixel lies inside the triangle's projection,
// and the inverse depth of a plane is affine in the pixel: 1/z = a u + b v + c. So a
// hit test is three edge functions and a depth is one dot product, with no division,
// in place of Moller-Trumbore. Corners in front of the near plane would project without
// bound, so each triangle is first cut by that plane (into one or two).
#include <Eigen/Core>

#include <vector>

#include "engine/geometry/camera.h"
#include "engine/visibility/view_geometry.h"

namespace sensable::visibility {

// visibility_rays.comp's Triangle, std430: four vec4.
struct ScreenTriangle {
  // Rows 0-2: an edge function (a, b, c) with a u + b v + c >= 0 inside, (a, b) a unit
  // vector, so that its value is a distance in pixels. Row 3: the inverse depth's plane.
  // The fourth column holds the projection's bounds u0, v0, u1, v1.
  float rows[4][4];
};
static_assert(sizeof(ScreenTriangle) == 64);

// Appends the parts of camera-frame triangle t beyond near_plane, projected into
// framebuffer coordinates (pixel i spans [i, i + 1)), and returns how many it appended:
// none for a triangle wholly before the near plane, wholly beyond the far plane, or
// seen edge-on.
int appendScreenTriangles(const Eigen::Vector3f* t, const geometry::CameraModel& camera, double near_plane, double far_plane,
                          std::vector<ScreenTriangle>& out);

// The bounds of the triangle's projection (cut at the near plane, as above) within
// `rect`; empty when none of it falls there. Tighter than the projection's bounds cut
// to `rect` for a triangle that leaves it: the sample grid inside the image is laid
// over these.
PlaneRegion projectedBoundsWithin(const Eigen::Vector3f* t, const geometry::CameraModel& camera, double near_plane,
                                  const PlaneRegion& rect);

}  // namespace sensable::visibility

#pragma once
// Tessellation of the primitive shapes model formats describe: planar polygons,
// cylinder sides and discs.
#include "engine/render/model.h"

namespace sensable::render {

// Appends a planar convex polygon (vertices in order, counter-clockwise seen from the
// side its normal points to) as a triangle fan with flat normals.
void appendPolygon(Mesh& mesh, const std::vector<Eigen::Vector3f>& polygon);

// The side of a cylinder around the axis a -> b: `segments` facets, outward radial
// normals, open ends (their rims are the boundary). Marked smooth.
Mesh cylinderSide(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius, int segments);

// A disc around `centre` in the plane spanned by the directions to p1 and p2, facing
// the side of (p1 - centre) x (p2 - centre).
Mesh disc(const Eigen::Vector3f& centre, const Eigen::Vector3f& p1, const Eigen::Vector3f& p2, float radius, int segments);

}  // namespace sensable::render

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

// A box standing on z = 0, centred in x and y.
Mesh box(const Eigen::Vector3f& size);

// Stairs climbing along +x from x = 0: `steps` treads of depth `run`, each `rise`
// higher, `width` wide (centred in y), one closed solid standing on z = 0.
Mesh stairs(int steps, float width, float rise, float run);

// Texture coordinates by planar projection along each vertex normal's dominant axis,
// one texture tile per `metres_per_tile`, so textures keep their scale on every face.
// With `distinct_axes`, faces across different axes start at different places in the
// tile, so that a box's sides show different texture, as a printed carton's do.
void planarUvs(Mesh& mesh, float metres_per_tile, bool distinct_axes = false);

}  // namespace sensable::render

#version 460
#extension GL_EXT_samplerless_texture_functions : require  // texel buffers without a sampler
// The control-node edge search with the hidden-line test by casting rays at the
// tracked objects' triangles, for small models: on a CPU device that costs far less
// than the fixed cost of a raster pass (edge_search_common.glsl has the search).
#extension GL_GOOGLE_include_directive : require
#include "edge_search_common.glsl"

layout(binding = 5) uniform textureBuffer triangles;  // RGBA32F, three per triangle: its camera-frame corners

// Camera depth of the nearest triangle the ray through pixel s meets (Moller-Trumbore;
// the ray's z component is 1, so its parameter is the depth); 1e30 when it meets none.
float nearestSurface(vec2 s) {
  vec3 dir = vec3((s.x - pc.intrinsics.z) / pc.intrinsics.x, (s.y - pc.intrinsics.w) / pc.intrinsics.y, 1.0);
  float nearest = 1e30;
  for (int t = 0; t < pc.triangle_count; ++t) {
    vec3 a = texelFetch(triangles, 3 * t).xyz;
    vec3 e1 = texelFetch(triangles, 3 * t + 1).xyz - a, e2 = texelFetch(triangles, 3 * t + 2).xyz - a;
    vec3 h = cross(dir, e2);
    float det = dot(e1, h);
    if (abs(det) < 1e-20) continue;  // the ray runs in the triangle's plane
    float inv = 1.0 / det;
    vec3 from_a = -a;
    float u = dot(from_a, h) * inv;
    if (u < 0.0 || u > 1.0) continue;
    vec3 q = cross(from_a, e1);
    float v = dot(dir, q) * inv;
    if (v < 0.0 || u + v > 1.0) continue;
    float depth = dot(e2, q) * inv;
    if (depth > 0.0) nearest = min(nearest, depth);
  }
  return nearest;
}

bool visible(vec2 p, vec2 n, float z) {
  if (pc.hidden_line == 0) return true;
  for (int side = 0; side < 3; ++side) {
    float surface = nearestSurface(p + (side == 0 ? 0.0 : (side == 1 ? 1.0 : -1.0)) * n);
    if (surface >= 1e30) return true;
    if (z <= surface * (1.0 + pc.tolerance) + 1e-3) return true;
  }
  return false;
}

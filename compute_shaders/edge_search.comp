#version 460
#extension GL_EXT_samplerless_texture_functions : require  // texel buffers without a sampler
// The control-node edge search with the hidden-line test on a depth render of every
// tracked object (edge_search_common.glsl has the search).
#extension GL_GOOGLE_include_directive : require
#include "edge_search_common.glsl"

layout(binding = 5) uniform sampler2D depth;  // D32 buffer depth of the objects

bool visible(vec2 p, vec2 n, float z) {
  if (pc.hidden_line == 0) return true;
  for (int side = 0; side < 3; ++side) {
    vec2 s = p + (side == 0 ? 0.0 : (side == 1 ? 1.0 : -1.0)) * n;
    ivec2 q = clamp(ivec2(floor(s + 0.5)), ivec2(0), ivec2(pc.width - 1, pc.height - 1));
    if (q.x < pc.window.x || q.y < pc.window.y || q.x >= pc.window.z || q.y >= pc.window.w) return true;
    float d = texelFetch(depth, q, 0).x;
    if (d >= 1.0) return true;
    float surface = pc.far_plane * pc.near_plane / (pc.far_plane - d * (pc.far_plane - pc.near_plane));
    if (z <= surface * (1.0 + pc.tolerance) + 1e-3) return true;
  }
  return false;
}

#version 460
// The control-node edge search (thesis §6.4, Fig. 6.2): from each node, step along
// its edge normal in both directions, nearest first, up to the cutoff, and record the
// signed distances of the first K edge pixels of the binary edge image. Optionally an
// edge pixel only counts when its gradient lies within an angle of the normal.
layout(local_size_x = 64) in;

layout(constant_id = 0) const bool CHECK_DIRECTION = false;

layout(binding = 0) uniform usamplerBuffer edges;     // R8: 255 on edge pixels
layout(binding = 1) uniform usamplerBuffer gradient;  // R32: int16 dx, dy per pixel (used when CHECK_DIRECTION)
layout(binding = 2) uniform samplerBuffer nodes;      // R32G32B32A32_SFLOAT: x, y, normal x, normal y
layout(std430, binding = 3) writeonly buffer Hits { vec4 hits[]; };  // per node: K distances, NaN when unused

layout(push_constant) uniform Params {
  int width;
  int height;
  int stride;     // bytes per row of the edge image; gradient entries per row
  int node_count;
  int cutoff;     // steps of one pixel along the normal, each way
  int k;          // hypotheses wanted, at most 4
  float min_cos;  // |cos| between gradient and normal an edge must reach (CHECK_DIRECTION)
  ivec4 roi;      // x0, y0, x1, y1: the front end's valid rectangle; no edges outside
} pc;

bool edgeAt(vec2 p, vec2 normal) {
  ivec2 q = ivec2(floor(p + 0.5));
  if (q.x < pc.roi.x || q.y < pc.roi.y || q.x >= pc.roi.z || q.y >= pc.roi.w) return false;
  int offset = q.y * pc.stride + q.x;
  if (texelFetch(edges, offset).x == 0u) return false;
  if (!CHECK_DIRECTION) return true;
  uint g = texelFetch(gradient, offset).x;
  vec2 grad = vec2(float(int(g << 16) >> 16), float(int(g) >> 16));
  float len = length(grad);
  return len > 0.0 && abs(dot(grad, normal)) >= pc.min_cos * len;
}

void main() {
  int i = int(gl_GlobalInvocationID.x);
  if (i >= pc.node_count) return;
  vec4 node = texelFetch(nodes, i);
  vec2 p = node.xy, n = node.zw;
  vec4 found = vec4(uintBitsToFloat(0x7FC00000u));  // quiet NaN: no hypothesis
  int count = 0;
  for (int s = 0; s <= pc.cutoff && count < pc.k; ++s) {
    for (int side = 0; side < 2 && count < pc.k; ++side) {
      if (s == 0 && side == 1) break;
      float d = side == 0 ? float(s) : -float(s);
      if (edgeAt(p + d * n, n)) {
        found[count] = d;
        ++count;
      }
    }
  }
  hits[i] = found;
}

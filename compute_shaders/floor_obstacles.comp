#version 460
// Ground-plane reconstruction, obstacles (thesis 5.1): a mosaic cell some view has seen
// whose gray level falls outside the floor's range is an obstacle (255), others 0.
// The opening that follows (overhead_morph) removes single-cell specks.
#extension GL_GOOGLE_include_directive : require
#include "packed_u8.glsl"

layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Mosaic { uint mosaic[]; };
layout(std430, binding = 1) readonly buffer Seen { uint seen[]; };
layout(std430, binding = 2) writeonly buffer Obstacles { uint obstacles[]; };

layout(push_constant) uniform Params {
  int words;
  uint floor_low, floor_high;  // the floor's gray levels, inclusive
} pc;

void main() {
  int w = int(gl_GlobalInvocationID.x);
  if (w >= pc.words) return;
  uvec4 gray = unpackBytes(mosaic[w]), covered = unpackBytes(seen[w]);
  uint out_word = 0u;
  for (int i = 0; i < 4; ++i)
    if (covered[i] != 0u && (gray[i] < pc.floor_low || gray[i] > pc.floor_high)) out_word |= 0xFFu << (8 * i);
  obstacles[w] = out_word;
}

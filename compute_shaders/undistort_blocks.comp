#version 460
// The per-pixel path of the undistortion, for the 16-pixel blocks listed at camera
// set-up whose samples do not fit undistort.comp's band (strong distortion).
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 64) in;

layout(push_constant) uniform Params {
  ivec4 rect;
  int width;
  int height;
  int stride;
  int frac_bits;
  int block_count;
} pc;

#include "undistort_common.glsl"

layout(std430, binding = 3) readonly buffer Blocks { uint blocks[]; };  // (y << 16) | first pixel x / 16

uint direct(uvec4 e) { return packBytes(uvec4(sampleAt(e.x), sampleAt(e.y), sampleAt(e.z), sampleAt(e.w))); }

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= uint(pc.block_count)) return;
  int y = int(blocks[i] >> 16), x = int(blocks[i] & 0xFFFFu) * 16;
  if (x < pc.rect.x || x >= pc.rect.z || y < pc.rect.y || y >= pc.rect.w) return;
  uint base = uint(y * pc.stride + x) >> 2;
  dst[base >> 2] = uvec4(direct(map_table[base]), direct(map_table[base + 1u]), direct(map_table[base + 2u]),
                         direct(map_table[base + 3u]));
}

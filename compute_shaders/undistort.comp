#version 460
// Lens undistortion by a precomputed remap table with bilinear interpolation and a
// constant zero border, as cv::remap(INTER_LINEAR, BORDER_CONSTANT) does. The table
// holds, per output pixel, the source position + 1 in unsigned fixed point (x in the
// low 16 bits, y in the high 16), or 0xFFFFFFFF where the source lies outside.
#extension GL_GOOGLE_include_directive : require
#include "packed_u8.glsl"

layout(local_size_x = 64, local_size_y = 4) in;

layout(std430, binding = 0) readonly buffer Src { uint src[]; };
layout(std430, binding = 1) readonly buffer Map { uint map_table[]; };
layout(std430, binding = 2) writeonly buffer Dst { uint dst[]; };

layout(push_constant) uniform Params {
  ivec4 rect;
  int width;
  int height;
  int stride;     // bytes per row of src and dst (multiple of 4)
  int frac_bits;  // fixed-point fraction bits of the table
} pc;

// Two horizontally adjacent source pixels (x, x+1) of row y; zero outside the image.
vec2 pair(int x, int y) {
  if (y < 0 || y >= pc.height) return vec2(0.0);
  if (x >= 0 && x + 1 < pc.width) {
    uint offset = uint(y * pc.stride + x);
    uint shift = (offset & 3u) * 8u;
    uint word = src[offset >> 2] >> shift;
    uint second = shift == 24u ? src[(offset >> 2) + 1u] : (word >> 8);
    return vec2(float(word & 0xFFu), float(second & 0xFFu));
  }
  float a = (x >= 0 && x < pc.width) ? float(byteOf(src[uint(y * pc.stride + x) >> 2], uint(y * pc.stride + x) & 3u)) : 0.0;
  int x1 = x + 1;
  float b = (x1 >= 0 && x1 < pc.width) ? float(byteOf(src[uint(y * pc.stride + x1) >> 2], uint(y * pc.stride + x1) & 3u)) : 0.0;
  return vec2(a, b);
}

void main() {
  int x = pc.rect.x + int(gl_GlobalInvocationID.x) * 4;
  int y = pc.rect.y + int(gl_GlobalInvocationID.y);
  if (x >= pc.rect.z || y >= pc.rect.w) return;
  float scale = 1.0 / float(1 << pc.frac_bits);
  uvec4 result = uvec4(0u);
  for (int i = 0; i < 4; ++i) {
    if (x + i >= pc.width) break;
    uint entry = map_table[uint(y * pc.width + x + i)];
    if (entry == 0xFFFFFFFFu) continue;
    // Fixed-point position, one pixel offset so the table stays unsigned.
    uint fx = entry & 0xFFFFu, fy = entry >> 16;
    int x0 = int(fx >> pc.frac_bits) - 1, y0 = int(fy >> pc.frac_bits) - 1;
    float ax = float(fx & ((1u << pc.frac_bits) - 1u)) * scale;
    float ay = float(fy & ((1u << pc.frac_bits) - 1u)) * scale;
    vec2 top = pair(x0, y0), bottom = pair(x0, y0 + 1);
    float value = mix(mix(top.x, top.y, ax), mix(bottom.x, bottom.y, ax), ay);
    result[i] = uint(value + 0.5);
  }
  dst[uint(y * pc.stride + x) >> 2] = packBytes(result);
}

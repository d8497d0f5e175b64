#version 460
// Lens undistortion by a precomputed remap table with bilinear interpolation and a
// constant zero border, as cv::remap(INTER_LINEAR, BORDER_CONSTANT) does. The table
// holds, per output pixel, the source position + 1 in unsigned fixed point (x in the
// low 16 bits, y in the high 16), or 0xFFFFFFFF where the source lies outside; its
// rows are padded to the image stride. Sixteen pixels per invocation.
#extension GL_GOOGLE_include_directive : require
#include "packed_u8.glsl"

layout(local_size_x = 64, local_size_y = 4) in;

layout(std430, binding = 0) readonly buffer Src { uint src[]; };
layout(std430, binding = 1) readonly buffer Map { uvec4 map_table[]; };  // four entries per element
layout(std430, binding = 2) writeonly buffer Dst { uvec4 dst[]; };

layout(push_constant) uniform Params {
  ivec4 rect;
  int width;
  int height;
  int stride;     // bytes per row of src and dst, and entries per row of the table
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
  uint o0 = uint(y * pc.stride + x), o1 = o0 + 1u;
  float a = (x >= 0 && x < pc.width) ? float(byteOf(src[o0 >> 2], o0 & 3u)) : 0.0;
  float b = (x + 1 >= 0 && x + 1 < pc.width) ? float(byteOf(src[o1 >> 2], o1 & 3u)) : 0.0;
  return vec2(a, b);
}

uint sampleAt(uint entry) {
  if (entry == 0xFFFFFFFFu) return 0u;
  // Fixed-point position, one pixel offset so the table stays unsigned.
  uint fx = entry & 0xFFFFu, fy = entry >> 16;
  int x0 = int(fx >> pc.frac_bits) - 1, y0 = int(fy >> pc.frac_bits) - 1;
  float scale = 1.0 / float(1 << pc.frac_bits);
  float ax = float(fx & ((1u << pc.frac_bits) - 1u)) * scale;
  float ay = float(fy & ((1u << pc.frac_bits) - 1u)) * scale;
  vec2 top = pair(x0, y0), bottom = pair(x0, y0 + 1);
  return uint(mix(mix(top.x, top.y, ax), mix(bottom.x, bottom.y, ax), ay) + 0.5);
}

void main() {
  int x = pc.rect.x + int(gl_GlobalInvocationID.x) * 16;
  int y = pc.rect.y + int(gl_GlobalInvocationID.y);
  if (x >= pc.rect.z || y >= pc.rect.w) return;
  uint base = uint(y * pc.stride + x) >> 2;  // in 4-pixel units
  uvec4 result;
  for (int q = 0; q < 4; ++q) {
    uvec4 entries = map_table[base + uint(q)];
    result[q] = packBytes(uvec4(sampleAt(entries.x), sampleAt(entries.y), sampleAt(entries.z), sampleAt(entries.w)));
  }
  dst[base >> 2] = result;
}

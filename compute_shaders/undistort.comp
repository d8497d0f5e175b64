#version 460
#extension GL_EXT_samplerless_texture_functions : require  // texel buffers without a sampler
// Lens undistortion by a precomputed remap table with bilinear interpolation and a
// constant zero border, as cv::remap(INTER_LINEAR, BORDER_CONSTANT) does; sixteen
// pixels per invocation. Every tap is a texel fetch from an R8 view of the source:
// CPU implementations such as lavapipe turn those into vector gathers, where
// storage-buffer loads would run lane by lane.
#extension GL_GOOGLE_include_directive : require
#include "packed_u8.glsl"
#include "block_grid.glsl"


layout(push_constant) uniform Params {
  ivec4 rect;
  int width;
  int height;
  int stride;     // bytes per row of src and dst, and entries per row of the table
  int frac_bits;  // fixed-point fraction bits of the table
} pc;

layout(binding = 0) uniform utextureBuffer src;        // R8: the distorted frame
layout(binding = 1) uniform utextureBuffer map_table;  // R32G32B32A32: four entries per texel
layout(std430, binding = 2) writeonly buffer Dst { uvec4 dst[]; };

const uint OUTSIDE = 0xFFFFFFFFu;  // no tap of the sample lies in the image

// Source pixel (x, y); zero outside the image (BORDER_CONSTANT).
uint tap(int x, int y) {
  bool inside = all(bvec4(x >= 0, x < pc.width, y >= 0, y < pc.height));
  uint v = texelFetch(src, y * pc.stride + x).x;
  return inside ? v : 0u;
}

// cv::remap's 8-bit bilinear interpolation: weights (32 - f) and f in 1/32 steps,
// products exact, one rounding at the end, so results match OpenCV bit for bit. The
// entry holds the source position + 1 in unsigned fixed point (x low, y high 16 bits).
uint sampleAt(uint entry) {
  uint fx = entry & 0xFFFFu, fy = entry >> 16;
  int x0 = int(fx >> pc.frac_bits) - 1, y0 = int(fy >> pc.frac_bits) - 1;
  uint mask = (1u << pc.frac_bits) - 1u, to_32nds = uint(5 - pc.frac_bits);
  uint ax = (fx & mask) << to_32nds, ay = (fy & mask) << to_32nds;
  uint top = tap(x0, y0) * (32u - ax) + tap(x0 + 1, y0) * ax;
  uint bottom = tap(x0, y0 + 1) * (32u - ax) + tap(x0 + 1, y0 + 1) * ax;
  uint v = (top * (32u - ay) + bottom * ay + 512u) >> 10;
  return entry == OUTSIDE ? 0u : v;
}

uint four(uvec4 e) { return packBytes(uvec4(sampleAt(e.x), sampleAt(e.y), sampleAt(e.z), sampleAt(e.w))); }

void main() {
  int x = pc.rect.x + blockIndex().x * 16;
  int y = pc.rect.y + blockIndex().y;
  if (x >= pc.rect.z || y >= pc.rect.w) return;
  int base = (y * pc.stride + x) >> 2;  // in texels of four entries
  dst[base >> 2] = vectorised(uvec4(four(texelFetch(map_table, base)), four(texelFetch(map_table, base + 1)),
                                    four(texelFetch(map_table, base + 2)), four(texelFetch(map_table, base + 3))));
}

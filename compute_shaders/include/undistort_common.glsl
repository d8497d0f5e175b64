// Shared by undistort.comp (the banded fast path) and undistort_blocks.comp (the
// per-pixel path for the few 16-pixel blocks whose samples do not fit a band).
// The remap table holds, per output pixel, the source position + 1 in unsigned fixed
// point (x in the low 16 bits, y in the high 16), or 0xFFFFFFFF where the source lies
// outside; its rows are padded to the image stride.
#ifndef UNDISTORT_COMMON_GLSL
#define UNDISTORT_COMMON_GLSL
#include "packed_u8.glsl"

// The including shader declares `pc` first, with rect, width, height, stride and
// frac_bits.

layout(std430, binding = 0) readonly buffer Src { uint src[]; };
layout(std430, binding = 1) readonly buffer Map { uvec4 map_table[]; };  // four entries per element
layout(std430, binding = 2) writeonly buffer Dst { uvec4 dst[]; };


// Two horizontally adjacent source pixels (x, x+1) of row y; zero outside the image.
uvec2 pair(int x, int y) {
  if (y < 0 || y >= pc.height) return uvec2(0u);
  if (x >= 0 && x + 1 < pc.width) {
    uint offset = uint(y * pc.stride + x);
    uint shift = (offset & 3u) * 8u;
    uint word = src[offset >> 2] >> shift;
    uint second = shift == 24u ? src[(offset >> 2) + 1u] : (word >> 8);
    return uvec2(word & 0xFFu, second & 0xFFu);
  }
  uint o0 = uint(y * pc.stride + x), o1 = o0 + 1u;
  uint a = (x >= 0 && x < pc.width) ? byteOf(src[o0 >> 2], o0 & 3u) : 0u;
  uint b = (x + 1 >= 0 && x + 1 < pc.width) ? byteOf(src[o1 >> 2], o1 & 3u) : 0u;
  return uvec2(a, b);
}

// Fixed-point source position of a table entry: integer pixel and fraction (in 1/32).
void decode(uint entry, out int x0, out int y0, out uvec2 frac) {
  uint fx = entry & 0xFFFFu, fy = entry >> 16;
  x0 = int(fx >> pc.frac_bits) - 1;  // one pixel offset keeps the table unsigned
  y0 = int(fy >> pc.frac_bits) - 1;
  uint mask = (1u << pc.frac_bits) - 1u;
  frac = uvec2(fx & mask, fy & mask) << uint(5 - pc.frac_bits);
}

// cv::remap's 8-bit bilinear interpolation: weights (32 - f) and f in 1/32 steps,
// products exact, one rounding at the end, so results match OpenCV bit for bit.
uint bilinear(uvec2 top, uvec2 bottom, uvec2 frac) {
  uint t = top.x * (32u - frac.x) + top.y * frac.x, b = bottom.x * (32u - frac.x) + bottom.y * frac.x;
  return (t * (32u - frac.y) + b * frac.y + 512u) >> 10;
}

uint sampleAt(uint entry) {
  if (entry == 0xFFFFFFFFu) return 0u;
  int x0, y0;
  uvec2 frac;
  decode(entry, x0, y0, frac);
  return bilinear(pair(x0, y0), pair(x0, y0 + 1), frac);
}

#endif

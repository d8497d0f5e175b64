// Shared by undistort.comp (the banded fast path) and undistort_blocks.comp (the
// per-pixel path for the few 16-pixel blocks whose samples do not fit a band):
// bindings and OpenCV's fixed-point bilinear interpolation.
// The remap table has one entry per output pixel, rows padded to the image stride, and
// 0xFFFFFFFF where the source lies outside. Banded blocks hold band-relative taps
// (BandedMap in frontend_impl.h); the others the source position + 1 in unsigned
// fixed point (x in the low 16 bits, y in the high 16).
#ifndef UNDISTORT_COMMON_GLSL
#define UNDISTORT_COMMON_GLSL
#include "packed_u8.glsl"

// The including shader declares `pc` first, with rect, width, height, stride and
// frac_bits.

layout(std430, binding = 0) readonly buffer Src { uint src[]; };
layout(std430, binding = 1) readonly buffer Map { uvec4 map_table[]; };  // four entries per element
layout(std430, binding = 2) writeonly buffer Dst { uvec4 dst[]; };

// cv::remap's 8-bit bilinear interpolation: weights (32 - f) and f in 1/32 steps,
// products exact, one rounding at the end, so results match OpenCV bit for bit.
uint bilinear(uvec2 top, uvec2 bottom, uvec2 frac) {
  uint t = top.x * (32u - frac.x) + top.y * frac.x, b = bottom.x * (32u - frac.x) + bottom.y * frac.x;
  return (t * (32u - frac.y) + b * frac.y + 512u) >> 10;
}

#endif

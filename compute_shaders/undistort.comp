#version 460
// Lens undistortion by a precomputed remap table with bilinear interpolation and a
// constant zero border, as cv::remap(INTER_LINEAR, BORDER_CONSTANT) does; sixteen
// pixels per invocation. Distortion is smooth, so the sixteen samples of a block
// nearly always fall in a band of four source rows and 32 columns, which eight
// vector loads bring into registers; the table, prepared once per camera
// (BandedMap), stores the band's origin per block and each sample relative to it.
// Blocks that do not fit are skipped here and done by undistort_blocks.comp from a
// list: CPU implementations run both sides of a divergent branch, so the rare slow
// path must not live in this shader.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 64, local_size_y = 4) in;

layout(push_constant) uniform Params {
  ivec4 rect;
  int width;
  int height;
  int stride;     // bytes per row of src and dst, and entries per row of the table
  int frac_bits;  // fixed-point fraction bits of the table
} pc;

#include "undistort_common.glsl"

layout(std430, binding = 3) readonly buffer Src16 { uvec4 src16[]; };  // the source, 16 pixels at a time
layout(std430, binding = 4) readonly buffer Origins { uint origins[]; };  // per block, see BandedMap

// The fast path keeps a band of four source rows x 32 pixels in registers.
uvec4 band_a0, band_a1, band_b0, band_b1, band_c0, band_c1, band_d0, band_d1;

// Sixteen source pixels of row y from column x (a multiple of 16), zero outside the image.
uvec4 bandLoad(int y, int x) {
  if (y < 0 || y >= pc.height || x >= pc.width) return uvec4(0u);
  uvec4 v = src16[uint(y * pc.stride + x) >> 4];
  int valid = pc.width - x;  // pixels of the vector inside the row
  if (valid < 16)
    for (int w = 0; w < 4; ++w) {
      int n = clamp(valid - 4 * w, 0, 4);
      v[w] &= n == 4 ? 0xFFFFFFFFu : (1u << (8 * n)) - 1u;
    }
  return v;
}

// Words w and w+1 (0 <= w < 7) of a 32-pixel band row held as two uvec4, funnel-
// shifted so that pixel c = 4w + s lands in the low byte.
uint bandBytes(uvec4 lo, uvec4 hi, int c) {
  int w = c >> 2, s = c & 3;
  uvec4 first = w < 4 ? lo : hi, second = w + 1 < 4 ? lo : hi;
  int i = w & 3, j = (w + 1) & 3;
  uint a = i == 0 ? first.x : i == 1 ? first.y : i == 2 ? first.z : first.w;
  uint b = j == 0 ? second.x : j == 1 ? second.y : j == 2 ? second.z : second.w;
  return s == 0 ? a : (a >> (8 * s)) | (b << (32 - 8 * s));
}

// Bilinear sample with the top-left tap at band row r (0..2), column c (0..30).
uint sampleBand(int r, int c, uvec2 frac) {
  uvec4 top_lo = r == 0 ? band_a0 : (r == 1 ? band_b0 : band_c0);
  uvec4 top_hi = r == 0 ? band_a1 : (r == 1 ? band_b1 : band_c1);
  uvec4 bottom_lo = r == 0 ? band_b0 : (r == 1 ? band_c0 : band_d0);
  uvec4 bottom_hi = r == 0 ? band_b1 : (r == 1 ? band_c1 : band_d1);
  uint t = bandBytes(top_lo, top_hi, c), u = bandBytes(bottom_lo, bottom_hi, c);
  return bilinear(uvec2(t & 0xFFu, (t >> 8) & 0xFFu), uvec2(u & 0xFFu, (u >> 8) & 0xFFu), frac);
}

// Four samples of the block from band-relative entries (see BandedMap).
uint fromBand(uvec4 e) {
  uint to_32nds = uint(5 - pc.frac_bits);
  uvec4 b;
  for (int k = 0; k < 4; ++k) {
    uint v = e[k];
    int r = int(v >> 15) & 3, c = int((v >> 10) & 31u);
    uvec2 frac = uvec2((v >> 5) & 31u, v & 31u) << to_32nds;
    b[k] = v == 0xFFFFFFFFu ? 0u : sampleBand(r, c, frac);
  }
  return packBytes(b);
}

void main() {
  int x = pc.rect.x + int(gl_GlobalInvocationID.x) * 16;
  int y = pc.rect.y + int(gl_GlobalInvocationID.y);
  if (x >= pc.rect.z || y >= pc.rect.w) return;
  uint origin = origins[uint(y * (pc.stride / 16) + x / 16)];
  if (origin == 0xFFFFFFFFu) return;  // not banded: undistort_blocks does it
  int top = int(origin & 0xFFFFu) - 1, bx = int(origin >> 16) * 16;
  band_a0 = bandLoad(top, bx);
  band_a1 = bandLoad(top, bx + 16);
  band_b0 = bandLoad(top + 1, bx);
  band_b1 = bandLoad(top + 1, bx + 16);
  band_c0 = bandLoad(top + 2, bx);
  band_c1 = bandLoad(top + 2, bx + 16);
  band_d0 = bandLoad(top + 3, bx);
  band_d1 = bandLoad(top + 3, bx + 16);
  uint base = uint(y * pc.stride + x) >> 2;  // in 4-pixel units
  dst[base >> 2] = uvec4(fromBand(map_table[base]), fromBand(map_table[base + 1u]), fromBand(map_table[base + 2u]),
                         fromBand(map_table[base + 3u]));
}

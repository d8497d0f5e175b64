#version 460
// Lens undistortion by a precomputed remap table with bilinear interpolation and a
// constant zero border, as cv::remap(INTER_LINEAR, BORDER_CONSTANT) does; sixteen
// pixels per invocation. Distortion is smooth, so the sixteen samples of a block
// nearly always fall in a band of four source rows and 32 columns, which eight
// vector loads bring into registers. Blocks that do not fit are skipped here and
// done by undistort_blocks.comp from a list built once per camera: CPU
// implementations run both sides of a divergent branch, so the rare slow path must
// not live in this shader.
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

// Word `w` (0..7) of a 32-pixel band row held as two uvec4.
uint bandWord(uvec4 lo, uvec4 hi, int w) {
  uvec4 v = w < 4 ? lo : hi;
  int i = w & 3;
  return i == 0 ? v.x : i == 1 ? v.y : i == 2 ? v.z : v.w;
}

// Pixels c and c+1 (-1 <= c < 31) of band row r (0..3); pixel -1 is the zero border.
vec2 bandPair(int r, int c) {
  uvec4 lo = r == 0 ? band_a0 : r == 1 ? band_b0 : r == 2 ? band_c0 : band_d0;
  uvec4 hi = r == 0 ? band_a1 : r == 1 ? band_b1 : r == 2 ? band_c1 : band_d1;
  if (c < 0) return vec2(0.0, float(lo.x & 0xFFu));
  uint shift = uint(c & 3) * 8u;
  uint word = bandWord(lo, hi, c >> 2) >> shift;
  uint second = shift == 24u ? bandWord(lo, hi, (c >> 2) + 1) : (word >> 8);
  return vec2(float(word & 0xFFu), float(second & 0xFFu));
}

// Widens the band extent by the samples of four table entries.
void extent(uvec4 e, inout ivec4 box) {
  for (int k = 0; k < 4; ++k) {
    if (e[k] == 0xFFFFFFFFu) continue;  // outside the source: 0 in either path
    int sx, sy;
    vec2 f;
    decode(e[k], sx, sy, f);
    box = ivec4(min(box.x, sx), min(box.y, sy), max(box.z, sx), max(box.w, sy));
  }
}

// Four samples from the band (top row min_y, first column bx).
uint fromBand(uvec4 e, int min_y, int bx) {
  uvec4 b;
  for (int k = 0; k < 4; ++k) {
    int sx, sy;
    vec2 f;
    decode(e[k], sx, sy, f);
    b[k] = e[k] == 0xFFFFFFFFu ? 0u : bilinear(bandPair(sy - min_y, sx - bx), bandPair(sy - min_y + 1, sx - bx), f);
  }
  return packBytes(b);
}

void main() {
  int x = pc.rect.x + int(gl_GlobalInvocationID.x) * 16;
  int y = pc.rect.y + int(gl_GlobalInvocationID.y);
  if (x >= pc.rect.z || y >= pc.rect.w) return;
  uint base = uint(y * pc.stride + x) >> 2;  // in 4-pixel units
  uvec4 e0 = map_table[base], e1 = map_table[base + 1u], e2 = map_table[base + 2u], e3 = map_table[base + 3u];
  // Distortion is smooth, so the sixteen samples usually fall in a band of four rows
  // and 32 columns, which eight vector loads bring into registers.
  ivec4 box = ivec4(1 << 30, 1 << 30, -(1 << 30), -(1 << 30));  // min x, min y, max x, max y
  extent(e0, box);
  extent(e1, box);
  extent(e2, box);
  extent(e3, box);
  int bx;
  if (!fitsBand(box, bx)) return;  // left to undistort_blocks
  {
    band_a0 = bandLoad(box.y, bx);
    band_a1 = bandLoad(box.y, bx + 16);
    band_b0 = bandLoad(box.y + 1, bx);
    band_b1 = bandLoad(box.y + 1, bx + 16);
    band_c0 = bandLoad(box.y + 2, bx);
    band_c1 = bandLoad(box.y + 2, bx + 16);
    band_d0 = bandLoad(box.y + 3, bx);
    band_d1 = bandLoad(box.y + 3, bx + 16);
    dst[base >> 2] =
        uvec4(fromBand(e0, box.y, bx), fromBand(e1, box.y, bx), fromBand(e2, box.y, bx), fromBand(e3, box.y, bx));
  }
}

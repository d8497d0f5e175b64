#version 460
#extension GL_EXT_samplerless_texture_functions : require  // texel buffers without a sampler
// Canny non-maximum suppression and double threshold, following cv::Canny's rules:
// the sector sobel.comp stored with each magnitude picks the neighbour pair (with
// OpenCV's asymmetric > / >= tests), magnitudes outside the image count as zero.
// Results go to two bit planes, 32 pixels per word: `strong` (above high) and `weak`
// (above low only), which the hysteresis sweeps work on 32 pixels at a time.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "packed_u8.glsl"
#include "block_grid.glsl"


layout(binding = 0) uniform utextureBuffer magnitude;  // R32G32B32A32: eight (magnitude, sector) per texel
const int ROWS = 4;  // rows per invocation

layout(std430, binding = 1) writeonly buffer Planes { uint planes[]; };  // strong plane, then weak plane

layout(push_constant) uniform Params {
  ivec4 rect;  // pixels; x0 and x1 multiples of 32
  int width;
  int height;
  int stride;  // pixels per row of the magnitude and gradient images
  int plane_words;  // words per row of a bit plane
  int low;
  int high;
} pc;

// Magnitudes of pixels x .. x+7 of row y (x a multiple of 8); zero outside the image.
uvec4 mags8(int y, int x) {
  if (y < 0 || y >= pc.height || x < 0 || x >= pc.width) return uvec4(0u);
  uvec4 v = texelFetch(magnitude, (y * pc.stride + x) >> 3);
  [[unroll]] for (int k = 0; k < 4; ++k) {  // mask pixels past the right edge
    if (x + 2 * k >= pc.width) v[k] = 0u;
    else if (x + 2 * k + 1 >= pc.width) v[k] &= 0xFFFFu;
  }
  return v;
}

int mag(uvec4 v, int i) { return int(half8(v, i) & 0x3FFFu); }
uint sector(uvec4 v, int i) { return half8(v, i) >> 14; }

// One pixel: magnitude m, its row neighbours l/r and the three above and below,
// compared along its sector. Branch-free (no short-circuit operators): CPU
// implementations execute both sides of divergent branches.
bool isMaximum(int m, int l, int r, int ul, int u, int ur, int dl, int d, int dr, uint s) {
  bool along_x = all(bvec2(m > l, m >= r));
  bool along_y = all(bvec2(m > u, m >= d));
  bool diagonal = s == 2u ? all(bvec2(m > ul, m > dr)) : all(bvec2(m > ur, m > dl));
  return s == 0u ? along_x : (s == 1u ? along_y : diagonal);
}

// Classes of eight pixels from the centre vectors of three rows (p: previous eight
// pixels, c: these, n: next eight): strong bits in .x, weak bits in .y.
uvec2 chunk(uvec4 ap, uvec4 ac, uvec4 an, uvec4 cp, uvec4 cc, uvec4 cn, uvec4 bp, uvec4 bc, uvec4 bn) {
  uvec2 bits = uvec2(0u);
  [[unroll]] for (int i = 0; i < 8; ++i) {
    int m = mag(cc, i);
    int l = i == 0 ? mag(cp, 7) : mag(cc, i - 1), r = i == 7 ? mag(cn, 0) : mag(cc, i + 1);
    int ul = i == 0 ? mag(ap, 7) : mag(ac, i - 1), ur = i == 7 ? mag(an, 0) : mag(ac, i + 1);
    int dl = i == 0 ? mag(bp, 7) : mag(bc, i - 1), dr = i == 7 ? mag(bn, 0) : mag(bc, i + 1);
    bool keep = all(bvec2(m > pc.low, isMaximum(m, l, r, ul, mag(ac, i), ur, dl, mag(bc, i), dr, sector(cc, i))));
    bits |= keep ? (m > pc.high ? uvec2(1u << i, 0u) : uvec2(0u, 1u << i)) : uvec2(0u);
  }
  return bits;
}

bool anyAbove(uvec4 v) {
  bool any = false;
  [[unroll]] for (int k = 0; k < 4; ++k) any = any || int(v[k] & 0x3FFFu) > pc.low || int((v[k] >> 16) & 0x3FFFu) > pc.low;
  return any;
}

// Pixels x-8 .. x+39 of row y in six vectors.
void loadRow(int y, int x, out uvec4 v0, out uvec4 v1, out uvec4 v2, out uvec4 v3, out uvec4 v4, out uvec4 v5) {
  v0 = mags8(y, x - 8), v1 = mags8(y, x), v2 = mags8(y, x + 8), v3 = mags8(y, x + 16), v4 = mags8(y, x + 24);
  v5 = mags8(y, x + 32);
}

void main() {
  int x = pc.rect.x + blockIndex().x * 32;
  int y0 = pc.rect.y + blockIndex().y * ROWS;
  if (x >= pc.rect.z || y0 >= pc.rect.w) return;
  uint plane = uint(pc.plane_words * pc.height);
  // A window of three rows (above a, centre c, below b) rolls down the ROWS rows, so
  // each row is fetched once.
  uvec4 a0, a1, a2, a3, a4, a5, c0, c1, c2, c3, c4, c5, b0, b1, b2, b3, b4, b5;
  loadRow(y0 - 1, x, a0, a1, a2, a3, a4, a5);
  loadRow(y0, x, c0, c1, c2, c3, c4, c5);
  [[unroll]] for (int r = 0; r < ROWS; ++r) {
    int y = y0 + r;
    loadRow(y + 1, x, b0, b1, b2, b3, b4, b5);
    uvec2 bits = uvec2(0u);
    if (anyAbove(c1) || anyAbove(c2) || anyAbove(c3) || anyAbove(c4)) {  // else no candidate: the common case
      uvec2 bits0 = chunk(a0, a1, a2, c0, c1, c2, b0, b1, b2);
      uvec2 bits1 = chunk(a1, a2, a3, c1, c2, c3, b1, b2, b3);
      uvec2 bits2 = chunk(a2, a3, a4, c2, c3, c4, b2, b3, b4);
      uvec2 bits3 = chunk(a3, a4, a5, c3, c4, c5, b3, b4, b5);
      bits = bits0 | (bits1 << 8) | (bits2 << 16) | (bits3 << 24);
    }
    if (y < pc.rect.w) {
      uint out_index = uint(y * pc.plane_words + x / 32);
      planes[out_index] = vectorised(bits.x);
      planes[plane + out_index] = vectorised(bits.y);
    }
    a0 = c0, a1 = c1, a2 = c2, a3 = c3, a4 = c4, a5 = c5;
    c0 = b0, c1 = b1, c2 = b2, c3 = b3, c4 = b4, c5 = b5;
  }
}

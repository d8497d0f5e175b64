#version 460
// 3x3 Sobel gradients with BORDER_REPLICATE, as cv::Canny computes them. Per pixel a
// 16-bit word with the L1 magnitude |dx| + |dy| (at most 2040, bits 0-13) and the
// non-maximum-suppression sector in bits 14-15, decided with cv::Canny's integer
// tan(22.5°) test: 0 compare along x, 1 along y, 2 the up-left/down-right diagonal,
// 3 the other one. Optionally (WRITE_GRADIENT) also dx and dy as signed 16-bit pairs
// for later consumers. Each invocation makes sixteen pixels in each of ROWS rows,
// rolling a window of three source rows.
#extension GL_GOOGLE_include_directive : require
#include "packed_u8.glsl"
#include "block_grid.glsl"


const int ROWS = 4;
layout(constant_id = 0) const bool WRITE_GRADIENT = true;

const int CANNY_SHIFT = 15;
const int TG22 = 13573;  // round(tan(22.5°) * 2^15), as cv::Canny

uint sectorOf(int dx, int dy) {
  int ax = abs(dx), ay = abs(dy) << CANNY_SHIFT;
  int tg22x = ax * TG22;
  int tg67x = tg22x + (ax << (CANNY_SHIFT + 1));
  return ay < tg22x ? 0u : (ay > tg67x ? 1u : ((dx ^ dy) < 0 ? 3u : 2u));
}

layout(binding = 0) uniform usamplerBuffer src;  // R8: the smoothed image
layout(std430, binding = 1) writeonly buffer Gradient { uvec4 gradient[]; };   // four pixels per element
layout(std430, binding = 2) writeonly buffer Magnitude { uvec4 magnitude[]; };  // eight pixels per element
layout(binding = 3) uniform usamplerBuffer src16;  // R32G32B32A32: the same, 16 pixels per texel

layout(push_constant) uniform Params {
  ivec4 rect;
  int width;
  int height;
  int stride;  // bytes per row of the 8-bit source (multiple of 16)
} pc;

// Pixels x-1 .. x+16 of row y (clamped to the image).
void loadRow(int y, int x, out int v[18]) {
  int row = clamp(y, 0, pc.height - 1) * pc.stride;
  if (x >= 16 && x + 16 < pc.width) {
    uvec4 mid = texelFetch(src16, (row + x) >> 4);
    v[0] = int(texelFetch(src, row + x - 1).x);
    for (int k = 0; k < 16; ++k) v[k + 1] = int(byte16(mid, k));
    v[17] = int(texelFetch(src, row + x + 16).x);
  } else {
    for (int k = 0; k < 18; ++k) v[k] = int(texelFetch(src, row + clamp(x - 1 + k, 0, pc.width - 1)).x);
  }
}

void main() {
  int x = pc.rect.x + blockIndex().x * 16;
  int y0 = pc.rect.y + blockIndex().y * ROWS;
  if (x >= pc.rect.z || y0 >= pc.rect.w) return;
  int a[18], b[18], c[18];
  loadRow(y0 - 1, x, a);
  loadRow(y0, x, b);
  for (int r = 0; r < ROWS; ++r) {  // no early exit, so the loop unrolls
    int y = y0 + r;
    bool inside = y < pc.rect.w;  // rows past the rectangle are computed but not stored
    loadRow(y + 1, x, c);
    uint grad_base = uint(y * pc.stride + x) >> 2, mag_base = uint(y * pc.stride + x) >> 3;
    uint mags[16];
    for (int q = 0; q < 4; ++q) {
      uvec4 g;
      for (int k = 0; k < 4; ++k) {
        int i = 4 * q + k;
        int dx = (a[i + 2] - a[i]) + 2 * (b[i + 2] - b[i]) + (c[i + 2] - c[i]);
        int dy = (c[i] + 2 * c[i + 1] + c[i + 2]) - (a[i] + 2 * a[i + 1] + a[i + 2]);
        g[k] = (uint(dx) & 0xFFFFu) | (uint(dy) << 16);
        mags[i] = uint(abs(dx) + abs(dy)) | (sectorOf(dx, dy) << 14);
      }
      if (WRITE_GRADIENT && inside) gradient[grad_base + uint(q)] = vectorised(g);
    }
    if (inside) magnitude[mag_base] = vectorised(uvec4(mags[0] | (mags[1] << 16), mags[2] | (mags[3] << 16), mags[4] | (mags[5] << 16),
                                mags[6] | (mags[7] << 16)));
    if (inside) magnitude[mag_base + 1u] = vectorised(uvec4(mags[8] | (mags[9] << 16), mags[10] | (mags[11] << 16),
                                     mags[12] | (mags[13] << 16), mags[14] | (mags[15] << 16)));
    a = b;
    b = c;
  }
}

#version 460
#extension GL_EXT_samplerless_texture_functions : require  // texel buffers without a sampler
// 3x3 Sobel gradients with BORDER_REPLICATE, as cv::Canny computes them. Per pixel a
// 16-bit word with the L1 magnitude |dx| + |dy| (at most 2040, bits 0-13) and the
// non-maximum-suppression sector in bits 14-15, decided with cv::Canny's integer
// tan(22.5°) test: 0 compare along x, 1 along y, 2 the up-left/down-right diagonal,
// 3 the other one. Optionally (WRITE_GRADIENT) also dx and dy as signed 16-bit pairs
// for later consumers. Each invocation makes sixteen pixels in each of ROWS rows,
// rolling a window of three packed source rows.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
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

layout(binding = 0) uniform utextureBuffer src;  // R8: the smoothed image
layout(std430, binding = 1) writeonly buffer Gradient { uvec4 gradient[]; };   // four pixels per element
layout(std430, binding = 2) writeonly buffer Magnitude { uvec4 magnitude[]; };  // eight pixels per element
layout(binding = 3) uniform utextureBuffer src16;  // R32G32B32A32: the same, 16 pixels per texel

layout(push_constant) uniform Params {
  ivec4 rect;
  int width;
  int height;
  int stride;  // bytes per row of the 8-bit source (multiple of 16)
} pc;

// Pixels x-1 .. x+16 of row y (clamped to the image) as bytes: `left` is pixel x-1,
// `mid` the sixteen from x, `right` pixel x+16. Kept packed: unpacked arrays for
// three rows would not fit in registers.
void loadRow(int y, int x, out uint left, out uvec4 mid, out uint right) {
  int row = clamp(y, 0, pc.height - 1) * pc.stride;
  if (x >= 16 && x + 16 < pc.width) {
    mid = texelFetch(src16, (row + x) >> 4);
    left = texelFetch(src, row + x - 1).x;
    right = texelFetch(src, row + x + 16).x;
  } else {
    [[unroll]] for (int q = 0; q < 4; ++q) {
      uvec4 b;
      [[unroll]] for (int k = 0; k < 4; ++k) b[k] = texelFetch(src, row + clamp(x + 4 * q + k, 0, pc.width - 1)).x;
      mid[q] = packBytes(b);
    }
    left = texelFetch(src, row + clamp(x - 1, 0, pc.width - 1)).x;
    right = texelFetch(src, row + clamp(x + 16, 0, pc.width - 1)).x;
  }
}

// Pixel j (0..17, from x-1) of a packed row.
int pixelAt(uint left, uvec4 mid, uint right, int j) {
  return int(j == 0 ? left : (j == 17 ? right : byte16(mid, j - 1)));
}

void main() {
  int x = pc.rect.x + blockIndex().x * 16;
  int y0 = pc.rect.y + blockIndex().y * ROWS;
  if (x >= pc.rect.z || y0 >= pc.rect.w) return;
  uint al, ar, bl, br, cl, cr;
  uvec4 am, bm, cm;
  loadRow(y0 - 1, x, al, am, ar);
  loadRow(y0, x, bl, bm, br);
  [[unroll]] for (int r = 0; r < ROWS; ++r) {
    int y = y0 + r;
    bool inside = y < pc.rect.w;  // rows past the rectangle are computed but not stored
    loadRow(y + 1, x, cl, cm, cr);
    uint grad_base = uint(y * pc.stride + x) >> 2, mag_base = uint(y * pc.stride + x) >> 3;
    // Column sums slide along the row: smooth (a + 2b + c) for dx, difference (c - a) for dy.
    int s0 = 0, s1 = 0, d0 = 0, d1 = 0;
    uvec4 mag_lo, mag_hi, grad;  // grad: (dx, dy) of the last four pixels
    [[unroll]] for (int j = 0; j < 18; ++j) {
      int above = pixelAt(al, am, ar, j), centre = pixelAt(bl, bm, br, j), below = pixelAt(cl, cm, cr, j);
      int s2 = above + 2 * centre + below, d2 = below - above;
      if (j >= 2) {
        int i = j - 2;
        int dx = s2 - s0, dy = d0 + 2 * d1 + d2;
        uint m = uint(abs(dx) + abs(dy)) | (sectorOf(dx, dy) << 14);
        uint word = (i & 1) == 0 ? m : (m << 16);
        if (i < 8) mag_lo[i >> 1] = (i & 1) == 0 ? word : mag_lo[i >> 1] | word;
        else mag_hi[(i - 8) >> 1] = (i & 1) == 0 ? word : mag_hi[(i - 8) >> 1] | word;
        grad[i & 3] = (uint(dx) & 0xFFFFu) | (uint(dy) << 16);
        if (WRITE_GRADIENT && inside && (i & 3) == 3) gradient[grad_base + uint(i >> 2)] = vectorised(grad);
      }
      s0 = s1, s1 = s2, d0 = d1, d1 = d2;
    }
    if (inside) {
      magnitude[mag_base] = vectorised(mag_lo);
      magnitude[mag_base + 1u] = vectorised(mag_hi);
    }
    al = bl, am = bm, ar = br;
    bl = cl, bm = cm, br = cr;
  }
}

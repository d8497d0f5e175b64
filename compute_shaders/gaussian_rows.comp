#version 460
#extension GL_EXT_samplerless_texture_functions : require  // texel buffers without a sampler
// Horizontal half of the separable Gaussian: 8-bit input, 8.8 fixed-point output
// (16-bit pixels), BORDER_REFLECT_101 as in cv::GaussianBlur, with the same integer
// kernel arithmetic as OpenCV's bit-exact 8-bit path (weights summing to 256, no
// rounding in this half). Two pixels share each 32-bit lane (SIMD within a
// register): a weighted sum of 8-bit values with weights summing to 256 never
// exceeds 16 bits. Thirty-two pixels per invocation; the radius is a specialization
// constant, the weights push constants (sigma may change every frame).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "packed_u8.glsl"
#include "block_grid.glsl"

const int MAX_RADIUS = 12;
layout(constant_id = 0) const int RADIUS = 3;

layout(binding = 0) uniform utextureBuffer src;  // R8: the source
layout(std430, binding = 1) writeonly buffer Dst { uvec4 dst[]; };  // eight 16-bit pixels per element
layout(binding = 2) uniform utextureBuffer src16;  // R32G32B32A32: the source, 16 pixels per texel

layout(push_constant) uniform Params {
  ivec4 rect;
  int width;
  int height;
  int stride;  // bytes per row of the 8-bit source (multiple of 16)
  int radius;  // equals RADIUS
  uint weights[MAX_RADIUS + 1];  // centre first; weights[0] + 2 * sum(others) == 256
} pc;

uvec4 w0, w1, w2, w3;  // pixels x-16 .. x+47; plain variables, not an array, so they stay in registers

uint wordAt(int j) {  // word j (0..15) of the window
  uvec4 v = j < 4 ? w0 : j < 8 ? w1 : j < 12 ? w2 : w3;
  return v[j & 3];
}

// Four pixels starting at x + p (-16 <= p <= 44) as one little-endian word.
uint bytesAt(int p) {
  int b = p + 16, j = b >> 2, s = b & 3;
  uint lo = wordAt(j);
  return s == 0 ? lo : (lo >> (8 * s)) | (wordAt(j + 1) << (32 - 8 * s));
}

const uint EVEN = 0x00FF00FFu;

// Sixteen pixels from column vx of the row starting at byte `row`, mirrored at the borders.
uvec4 reflected(uint row, int vx) {
  uvec4 v;
  [[unroll]] for (int q = 0; q < 4; ++q) {
    uvec4 b;
    [[unroll]] for (int k = 0; k < 4; ++k) {
      uint o = row + uint(reflect101(vx + 4 * q + k, pc.width));
      b[k] = texelFetch(src, int(o)).x;
    }
    v[q] = packBytes(b);
  }
  return v;
}

// Sixteen blurred pixels from x + h (h = 0 or 16) as 16-bit pairs: pixels 0-7 in lo,
// 8-15 in hi.
void blurHalf(int h, out uvec4 lo, out uvec4 hi) {
  [[unroll]] for (int q = 0; q < 4; ++q) {
    uint c = bytesAt(h + 4 * q);
    uint even = pc.weights[0] * (c & EVEN);         // pixels 4q and 4q+2
    uint odd = pc.weights[0] * ((c >> 8) & EVEN);   // pixels 4q+1 and 4q+3
    [[unroll]] for (int t = 1; t <= RADIUS; ++t) {
      uint l = bytesAt(h + 4 * q - t), r = bytesAt(h + 4 * q + t);
      even += pc.weights[t] * ((l & EVEN) + (r & EVEN));
      odd += pc.weights[t] * (((l >> 8) & EVEN) + ((r >> 8) & EVEN));
    }
    uint first = (even & 0xFFFFu) | (odd << 16), second = (even >> 16) | (odd & 0xFFFF0000u);
    if (q < 2) {
      lo[2 * q] = first;
      lo[2 * q + 1] = second;
    } else {
      hi[2 * q - 4] = first;
      hi[2 * q - 3] = second;
    }
  }
}

void main() {
  int x = pc.rect.x + blockIndex().x * 32;  // 32 pixels per invocation, from a multiple of 16
  int y = pc.rect.y + blockIndex().y;
  if (x >= pc.rect.z || y >= pc.rect.w) return;
  uint row = uint(y * pc.stride);
  if (x - 16 >= 0 && x + 47 < pc.width) {
    int v = int(row + uint(x)) >> 4;
    w0 = texelFetch(src16, v - 1);
    w1 = texelFetch(src16, v);
    w2 = texelFetch(src16, v + 1);
    w3 = texelFetch(src16, v + 2);
  } else {  // near the left or right border: reflect pixel by pixel
    w0 = reflected(row, x - 16);
    w1 = reflected(row, x);
    w2 = reflected(row, x + 16);
    w3 = reflected(row, x + 32);
  }
  uvec4 lo, hi;
  uint out_index = uint(y * pc.stride + x) >> 3;  // in 8-pixel units
  blurHalf(0, lo, hi);
  dst[out_index] = vectorised(lo);
  dst[out_index + 1u] = vectorised(hi);
  if (x + 16 >= pc.rect.z) return;  // the rectangle ends half way through the invocation
  blurHalf(16, lo, hi);
  dst[out_index + 2u] = vectorised(lo);
  dst[out_index + 3u] = vectorised(hi);
}

#version 460
// Horizontal half of the separable Gaussian: 8-bit input, 8.8 fixed-point output
// (two 16-bit pixels per word), BORDER_REFLECT_101 as in cv::GaussianBlur. The
// kernel arrives in push constants so sigma can change every frame.
#extension GL_GOOGLE_include_directive : require
#include "packed_u8.glsl"

layout(local_size_x = 64, local_size_y = 4) in;

const int MAX_RADIUS = 12;

layout(std430, binding = 0) readonly buffer Src { uint src[]; };
layout(std430, binding = 1) writeonly buffer Dst { uint dst[]; };  // row stride: stride / 2 words

layout(push_constant) uniform Params {
  ivec4 rect;
  int width;
  int height;
  int stride;  // bytes per row of the 8-bit source (multiple of 4)
  int radius;
  float weights[MAX_RADIUS + 1];  // centre first
} pc;

void main() {
  int x = pc.rect.x + int(gl_GlobalInvocationID.x) * 4;
  int y = pc.rect.y + int(gl_GlobalInvocationID.y);
  if (x >= pc.rect.z || y >= pc.rect.w) return;
  int r = pc.radius;
  uint row = uint(y * pc.stride);
  // Source pixels x - r .. x + 3 + r.
  float px[4 + 2 * MAX_RADIUS];
  int n = 4 + 2 * r;
  if (x - r >= 0 && x + 3 + r < pc.width) {
    int first_word = (x - r) >> 2, last_word = (x + 3 + r) >> 2;
    int base = first_word * 4 - (x - r);  // position of the first word's byte 0 in px[]
    for (int w = first_word; w <= last_word; ++w) {
      uvec4 b = unpackBytes(src[(row >> 2) + uint(w)]);
      for (int k = 0; k < 4; ++k) {
        int i = base + (w - first_word) * 4 + k;
        if (i >= 0 && i < n) px[i] = float(b[k]);
      }
    }
  } else {
    for (int i = 0; i < n; ++i) {
      uint o = row + uint(reflect101(x - r + i, pc.width));
      px[i] = float(byteOf(src[o >> 2], o & 3u));
    }
  }
  uint out16[4];
  for (int i = 0; i < 4; ++i) {
    float sum = pc.weights[0] * px[i + r];
    for (int k = 1; k <= r; ++k) sum += pc.weights[k] * (px[i + r - k] + px[i + r + k]);
    out16[i] = uint(sum * 256.0 + 0.5);
  }
  uint out_index = uint(y * (pc.stride / 2) + x / 2);
  dst[out_index] = out16[0] | (out16[1] << 16);
  dst[out_index + 1u] = out16[2] | (out16[3] << 16);
}

#version 460
// Horizontal half of the separable Gaussian: 8-bit input, 8.8 fixed-point output
// (two 16-bit pixels per word), BORDER_REFLECT_101 as in cv::GaussianBlur. The
// radius is a specialization constant, so the window lives in registers; the
// weights arrive in push constants, so sigma can change every frame.
#extension GL_GOOGLE_include_directive : require
#include "packed_u8.glsl"

layout(local_size_x = 64, local_size_y = 4) in;

const int MAX_RADIUS = 12;
layout(constant_id = 0) const int RADIUS = 3;
const int SIDE_WORDS = (RADIUS + 3) / 4;  // words needed on each side of the centre word

layout(std430, binding = 0) readonly buffer Src { uint src[]; };
layout(std430, binding = 1) writeonly buffer Dst { uint dst[]; };  // row stride: stride / 2 words

layout(push_constant) uniform Params {
  ivec4 rect;
  int width;
  int height;
  int stride;  // bytes per row of the 8-bit source (multiple of 4)
  int radius;  // equals RADIUS
  float weights[MAX_RADIUS + 1];  // centre first
} pc;

// Pixel x + p from the window of words around x (p may be negative).
#define PX(p) float(byteOf(window[((p) + 4 * SIDE_WORDS) >> 2], uint(((p) + 4 * SIDE_WORDS) & 3)))

void main() {
  int x = pc.rect.x + int(gl_GlobalInvocationID.x) * 4;
  int y = pc.rect.y + int(gl_GlobalInvocationID.y);
  if (x >= pc.rect.z || y >= pc.rect.w) return;
  uint row = uint(y * pc.stride);
  uint window[2 * SIDE_WORDS + 1];
  if (x - 4 * SIDE_WORDS >= 0 && x + 4 * SIDE_WORDS + 3 < pc.width) {
    for (int w = 0; w < 2 * SIDE_WORDS + 1; ++w) window[w] = src[(row >> 2) + uint(x / 4 - SIDE_WORDS + w)];
  } else {  // near the left or right border: reflect pixel by pixel
    for (int w = 0; w < 2 * SIDE_WORDS + 1; ++w) {
      uvec4 b;
      for (int k = 0; k < 4; ++k) {
        uint o = row + uint(reflect101(x + 4 * (w - SIDE_WORDS) + k, pc.width));
        b[k] = byteOf(src[o >> 2], o & 3u);
      }
      window[w] = packBytes(b);
    }
  }
  uint out16[4];
  for (int i = 0; i < 4; ++i) {
    float sum = pc.weights[0] * PX(i);
    for (int k = 1; k <= RADIUS; ++k) sum += pc.weights[k] * (PX(i - k) + PX(i + k));
    out16[i] = uint(sum * 256.0 + 0.5);
  }
  uint out_index = uint(y * (pc.stride / 2) + x / 2);
  dst[out_index] = out16[0] | (out16[1] << 16);
  dst[out_index + 1u] = out16[2] | (out16[3] << 16);
}

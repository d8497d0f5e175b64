#version 460
// Horizontal half of the separable Gaussian: 8-bit input, 8.8 fixed-point output
// (16-bit pixels), BORDER_REFLECT_101 as in cv::GaussianBlur. Sixteen pixels per
// invocation from a register window of three 16-pixel vectors. The radius is a
// specialization constant; the weights arrive in push constants, so sigma can change
// every frame.
#extension GL_GOOGLE_include_directive : require
#include "packed_u8.glsl"

layout(local_size_x = 64, local_size_y = 4) in;

const int MAX_RADIUS = 12;
layout(constant_id = 0) const int RADIUS = 3;

layout(std430, binding = 0) readonly buffer Src { uint src[]; };
layout(std430, binding = 1) writeonly buffer Dst { uvec4 dst[]; };  // eight 16-bit pixels per element
layout(std430, binding = 2) readonly buffer Src16 { uvec4 src16[]; };  // the source, 16 pixels at a time

layout(push_constant) uniform Params {
  ivec4 rect;
  int width;
  int height;
  int stride;  // bytes per row of the 8-bit source (multiple of 16)
  int radius;  // equals RADIUS
  float weights[MAX_RADIUS + 1];  // centre first
} pc;

// Pixel x + p (-16 <= p < 32) from the window.
#define PX(p) float(byte16(window[((p) + 16) >> 4], ((p) + 16) & 15))

void main() {
  int x = pc.rect.x + int(gl_GlobalInvocationID.x) * 16;
  int y = pc.rect.y + int(gl_GlobalInvocationID.y);
  if (x >= pc.rect.z || y >= pc.rect.w) return;
  uint row = uint(y * pc.stride);
  uvec4 window[3];
  if (x - 16 >= 0 && x + 31 < pc.width) {
    uint v = (row + uint(x)) >> 4;
    window[0] = src16[v - 1u];
    window[1] = src16[v];
    window[2] = src16[v + 1u];
  } else {  // near the left or right border: reflect pixel by pixel
    for (int w = 0; w < 3; ++w)
      for (int q = 0; q < 4; ++q) {
        uvec4 b;
        for (int k = 0; k < 4; ++k) {
          uint o = row + uint(reflect101(x - 16 + 16 * w + 4 * q + k, pc.width));
          b[k] = byteOf(src[o >> 2], o & 3u);
        }
        window[w][q] = packBytes(b);
      }
  }
  uint out16[16];
  for (int i = 0; i < 16; ++i) {
    float sum = pc.weights[0] * PX(i);
    for (int k = 1; k <= RADIUS; ++k) sum += pc.weights[k] * (PX(i - k) + PX(i + k));
    out16[i] = uint(sum * 256.0 + 0.5);
  }
  uint out_index = uint(y * pc.stride + x) >> 3;  // in 8-pixel units
  dst[out_index] = uvec4(out16[0] | (out16[1] << 16), out16[2] | (out16[3] << 16), out16[4] | (out16[5] << 16),
                         out16[6] | (out16[7] << 16));
  dst[out_index + 1u] = uvec4(out16[8] | (out16[9] << 16), out16[10] | (out16[11] << 16),
                              out16[12] | (out16[13] << 16), out16[14] | (out16[15] << 16));
}

#version 460
// Vertical half of the separable Gaussian: 8.8 fixed-point input from
// gaussian_rows, rounded 8-bit output, BORDER_REFLECT_101. Each invocation produces
// four pixels in each of ROWS consecutive rows, so every input row it loads serves
// up to 2 * RADIUS + 1 outputs.
#extension GL_GOOGLE_include_directive : require
#include "packed_u8.glsl"

layout(local_size_x = 64, local_size_y = 1) in;

const int MAX_RADIUS = 12;
layout(constant_id = 0) const int RADIUS = 3;
const int ROWS = 8;

layout(std430, binding = 0) readonly buffer Src { uint src[]; };  // two 16-bit pixels per word
layout(std430, binding = 1) writeonly buffer Dst { uint dst[]; };

layout(push_constant) uniform Params {
  ivec4 rect;
  int width;
  int height;
  int stride;
  int radius;
  float weights[MAX_RADIUS + 1];
} pc;

vec4 rowAt(int y, int x) {
  uint i = uint(reflect101(y, pc.height) * (pc.stride / 2) + x / 2);
  uint a = src[i], b = src[i + 1u];
  return vec4(float(a & 0xFFFFu), float(a >> 16), float(b & 0xFFFFu), float(b >> 16));
}

void main() {
  int x = pc.rect.x + int(gl_GlobalInvocationID.x) * 4;
  int y0 = pc.rect.y + int(gl_GlobalInvocationID.y) * ROWS;
  if (x >= pc.rect.z || y0 >= pc.rect.w) return;
  vec4 window[ROWS + 2 * RADIUS];
  for (int r = 0; r < ROWS + 2 * RADIUS; ++r) window[r] = rowAt(y0 - RADIUS + r, x);
  for (int r = 0; r < ROWS; ++r) {
    int y = y0 + r;
    if (y >= pc.rect.w) break;
    vec4 sum = pc.weights[0] * window[r + RADIUS];
    for (int k = 1; k <= RADIUS; ++k) sum += pc.weights[k] * (window[r + RADIUS - k] + window[r + RADIUS + k]);
    dst[uint(y * pc.stride + x) >> 2] = packBytes(uvec4(sum * (1.0 / 256.0) + 0.5));
  }
}

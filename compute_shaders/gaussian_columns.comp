#version 460
// Vertical half of the separable Gaussian: 8.8 fixed-point input from
// gaussian_rows, rounded 8-bit output, BORDER_REFLECT_101, sixteen pixels per
// invocation.
#extension GL_GOOGLE_include_directive : require
#include "packed_u8.glsl"

layout(local_size_x = 64, local_size_y = 4) in;

const int MAX_RADIUS = 12;
layout(constant_id = 0) const int RADIUS = 3;

layout(std430, binding = 0) readonly buffer Src { uvec4 src[]; };  // eight 16-bit pixels per element
layout(std430, binding = 1) writeonly buffer Dst { uvec4 dst[]; };  // sixteen 8-bit pixels per element

layout(push_constant) uniform Params {
  ivec4 rect;
  int width;
  int height;
  int stride;
  int radius;
  float weights[MAX_RADIUS + 1];
} pc;

// Sixteen 8.8 values of row y (reflected) as four vec4.
void loadRow(int y, int x, out vec4 a, out vec4 b, out vec4 c, out vec4 d) {
  uint i = uint(reflect101(y, pc.height) * pc.stride + x) >> 3;
  uvec4 lo = src[i], hi = src[i + 1u];
  a = vec4(lo.x & 0xFFFFu, lo.x >> 16, lo.y & 0xFFFFu, lo.y >> 16);
  b = vec4(lo.z & 0xFFFFu, lo.z >> 16, lo.w & 0xFFFFu, lo.w >> 16);
  c = vec4(hi.x & 0xFFFFu, hi.x >> 16, hi.y & 0xFFFFu, hi.y >> 16);
  d = vec4(hi.z & 0xFFFFu, hi.z >> 16, hi.w & 0xFFFFu, hi.w >> 16);
}

void main() {
  int x = pc.rect.x + int(gl_GlobalInvocationID.x) * 16;
  int y = pc.rect.y + int(gl_GlobalInvocationID.y);
  if (x >= pc.rect.z || y >= pc.rect.w) return;
  vec4 a, b, c, d, a2, b2, c2, d2;
  loadRow(y, x, a, b, c, d);
  vec4 s0 = pc.weights[0] * a, s1 = pc.weights[0] * b, s2 = pc.weights[0] * c, s3 = pc.weights[0] * d;
  for (int k = 1; k <= RADIUS; ++k) {
    loadRow(y - k, x, a, b, c, d);
    loadRow(y + k, x, a2, b2, c2, d2);
    float w = pc.weights[k];
    s0 += w * (a + a2);
    s1 += w * (b + b2);
    s2 += w * (c + c2);
    s3 += w * (d + d2);
  }
  const float scale = 1.0 / 256.0;
  dst[uint(y * pc.stride + x) >> 4] = uvec4(packBytes(uvec4(s0 * scale + 0.5)), packBytes(uvec4(s1 * scale + 0.5)),
                                            packBytes(uvec4(s2 * scale + 0.5)), packBytes(uvec4(s3 * scale + 0.5)));
}

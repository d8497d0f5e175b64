#version 460
// Vertical half of the separable Gaussian: 8.8 fixed-point input from
// gaussian_rows, integer weights summing to 256, the 16.16 sum rounded to 8 bits as
// OpenCV's bit-exact path does; BORDER_REFLECT_101, sixteen pixels per invocation.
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
  uint weights[MAX_RADIUS + 1];  // centre first; weights[0] + 2 * sum(others) == 256
} pc;

// Sixteen 8.8 values of row y (reflected) as four uvec4.
void loadRow(int y, int x, out uvec4 a, out uvec4 b, out uvec4 c, out uvec4 d) {
  uint i = uint(reflect101(y, pc.height) * pc.stride + x) >> 3;
  uvec4 lo = src[i], hi = src[i + 1u];
  a = uvec4(lo.x & 0xFFFFu, lo.x >> 16, lo.y & 0xFFFFu, lo.y >> 16);
  b = uvec4(lo.z & 0xFFFFu, lo.z >> 16, lo.w & 0xFFFFu, lo.w >> 16);
  c = uvec4(hi.x & 0xFFFFu, hi.x >> 16, hi.y & 0xFFFFu, hi.y >> 16);
  d = uvec4(hi.z & 0xFFFFu, hi.z >> 16, hi.w & 0xFFFFu, hi.w >> 16);
}

uint round8(uvec4 sum) { return packBytes((sum + 32768u) >> 16); }

void main() {
  int x = pc.rect.x + int(gl_GlobalInvocationID.x) * 16;
  int y = pc.rect.y + int(gl_GlobalInvocationID.y);
  if (x >= pc.rect.z || y >= pc.rect.w) return;
  uvec4 a, b, c, d, a2, b2, c2, d2;
  loadRow(y, x, a, b, c, d);
  uint w0 = pc.weights[0];
  uvec4 s0 = w0 * a, s1 = w0 * b, s2 = w0 * c, s3 = w0 * d;
  for (int k = 1; k <= RADIUS; ++k) {
    loadRow(y - k, x, a, b, c, d);
    loadRow(y + k, x, a2, b2, c2, d2);
    uint w = pc.weights[k];
    s0 += w * (a + a2);
    s1 += w * (b + b2);
    s2 += w * (c + c2);
    s3 += w * (d + d2);
  }
  dst[uint(y * pc.stride + x) >> 4] = uvec4(round8(s0), round8(s1), round8(s2), round8(s3));
}

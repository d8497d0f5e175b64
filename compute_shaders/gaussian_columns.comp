#version 460
#extension GL_EXT_samplerless_texture_functions : require  // texel buffers without a sampler
// Vertical half of the separable Gaussian: 8.8 fixed-point input from
// gaussian_rows, integer weights summing to 256, the 16.16 sum rounded to 8 bits as
// OpenCV's bit-exact path does; BORDER_REFLECT_101, sixteen pixels in two rows per
// invocation.
#extension GL_GOOGLE_include_directive : require
#include "packed_u8.glsl"
#include "block_grid.glsl"


const int MAX_RADIUS = 12;
layout(constant_id = 0) const int RADIUS = 3;

layout(binding = 0) uniform utextureBuffer src;  // R32G32B32A32: eight 16-bit pixels per texel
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
  int i = (reflect101(y, pc.height) * pc.stride + x) >> 3;
  uvec4 lo = texelFetch(src, i), hi = texelFetch(src, i + 1);
  a = uvec4(lo.x & 0xFFFFu, lo.x >> 16, lo.y & 0xFFFFu, lo.y >> 16);
  b = uvec4(lo.z & 0xFFFFu, lo.z >> 16, lo.w & 0xFFFFu, lo.w >> 16);
  c = uvec4(hi.x & 0xFFFFu, hi.x >> 16, hi.y & 0xFFFFu, hi.y >> 16);
  d = uvec4(hi.z & 0xFFFFu, hi.z >> 16, hi.w & 0xFFFFu, hi.w >> 16);
}

uint round8(uvec4 sum) { return packBytes((sum + 32768u) >> 16); }

// Output rows y .. y+3 from input rows y-RADIUS .. y+3+RADIUS, each loaded once and
// added to whichever sums it reaches (plain accumulators, no arrays).
void accumulate(int k, uvec4 a, uvec4 b, uvec4 c, uvec4 d, inout uvec4 s0, inout uvec4 s1, inout uvec4 s2,
                inout uvec4 s3) {
  if (k < -RADIUS || k > RADIUS) return;
  uint w = pc.weights[abs(k)];
  s0 += w * a, s1 += w * b, s2 += w * c, s3 += w * d;
}

void main() {
  int x = pc.rect.x + blockIndex().x * 16;
  int y = pc.rect.y + blockIndex().y * 4;
  if (x >= pc.rect.z || y >= pc.rect.w) return;
  uvec4 p0 = uvec4(0u), p1 = uvec4(0u), p2 = uvec4(0u), p3 = uvec4(0u);
  uvec4 q0 = uvec4(0u), q1 = uvec4(0u), q2 = uvec4(0u), q3 = uvec4(0u);
  uvec4 r0 = uvec4(0u), r1 = uvec4(0u), r2 = uvec4(0u), r3 = uvec4(0u);
  uvec4 t0 = uvec4(0u), t1 = uvec4(0u), t2 = uvec4(0u), t3 = uvec4(0u);
  for (int k = -RADIUS; k <= RADIUS + 3; ++k) {
    uvec4 a, b, c, d;
    loadRow(y + k, x, a, b, c, d);
    accumulate(k, a, b, c, d, p0, p1, p2, p3);
    accumulate(k - 1, a, b, c, d, q0, q1, q2, q3);
    accumulate(k - 2, a, b, c, d, r0, r1, r2, r3);
    accumulate(k - 3, a, b, c, d, t0, t1, t2, t3);
  }
  uint row = uint(pc.stride) >> 4, base = uint(y * pc.stride + x) >> 4;
  dst[base] = vectorised(uvec4(round8(p0), round8(p1), round8(p2), round8(p3)));
  if (y + 1 < pc.rect.w) dst[base + row] = vectorised(uvec4(round8(q0), round8(q1), round8(q2), round8(q3)));
  if (y + 2 < pc.rect.w) dst[base + 2u * row] = vectorised(uvec4(round8(r0), round8(r1), round8(r2), round8(r3)));
  if (y + 3 < pc.rect.w) dst[base + 3u * row] = vectorised(uvec4(round8(t0), round8(t1), round8(t2), round8(t3)));
}

#version 460
// Overhead camera (thesis 4.2), step 1: colour segmentation of a UYVY (YUV 4:2:2)
// frame by per-class YUV boxes, as cv::inRange on (Y, U, V) with bounds inclusive.
// Bit k of a pixel's mask byte says it lies in class k's box; all classes come from
// one pass. One invocation makes four pixels (one mask word) from two UYVY words.
#extension GL_GOOGLE_include_directive : require
#include "packed_u8.glsl"

layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Frame { uint frame[]; };  // U0 Y0 V0 Y1 per pixel pair
layout(std430, binding = 1) writeonly buffer Mask { uint mask[]; };   // four pixels per word

layout(push_constant) uniform Params {
  uvec4 low[2], high[2];  // class k's bounds: Y | U << 8 | V << 16 in component k of low/high[k / 4]
  int words;              // width * height / 4
  int classes;
} pc;

uint classify(uint y, uint u, uint v) {
  uint bits = 0u;
  for (int k = 0; k < pc.classes; ++k) {
    uvec4 lo = unpackBytes(pc.low[k >> 2][k & 3]), hi = unpackBytes(pc.high[k >> 2][k & 3]);
    if (y >= lo.x && y <= hi.x && u >= lo.y && u <= hi.y && v >= lo.z && v <= hi.z) bits |= 1u << k;
  }
  return bits;
}

void main() {
  int w = int(gl_GlobalInvocationID.x);
  if (w >= pc.words) return;
  uvec4 a = unpackBytes(frame[2 * w]), b = unpackBytes(frame[2 * w + 1]);  // U0 Y0 V0 Y1, U2 Y2 V2 Y3
  mask[w] = classify(a.y, a.x, a.z) | classify(a.w, a.x, a.z) << 8 | classify(b.y, b.x, b.z) << 16 | classify(b.w, b.x, b.z) << 24;
}

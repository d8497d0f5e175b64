#version 460
#extension GL_EXT_samplerless_texture_functions : require  // texel buffers without a sampler
// Final binary edge image from the strong bit plane: 255 for edge pixels, else 0,
// one bit-plane word (32 pixels) per invocation.

#extension GL_GOOGLE_include_directive : require
#include "packed_u8.glsl"
#include "block_grid.glsl"

layout(binding = 0) uniform utextureBuffer planes;  // R32: the strong bit plane first
layout(std430, binding = 1) writeonly buffer Edges { uvec4 edges[]; };

layout(push_constant) uniform Params {
  ivec4 rect;  // pixels
  int width;
  int height;
  int stride;
  int plane_words;
} pc;

// Spreads bits 0..3 to bytes 0..3, each as 0 or 255.
uint expand4(uint bits) {
  return ((bits & 1u) | ((bits & 2u) << 7) | ((bits & 4u) << 14) | ((bits & 8u) << 21)) * 255u;
}

void main() {
  int x = pc.rect.x + blockIndex().x * 32;  // rect.x is a multiple of 32
  int y = pc.rect.y + blockIndex().y;
  if (x >= pc.rect.z || y >= pc.rect.w) return;
  uint bits = texelFetch(planes, y * pc.plane_words + x / 32).x;
  uint out_index = uint(y * pc.stride + x) >> 4;
  edges[out_index] = vectorised(uvec4(expand4(bits), expand4(bits >> 4), expand4(bits >> 8), expand4(bits >> 12)));
  if (x + 16 < pc.rect.z)  // rect.z may end half way through a word (at the row stride)
    edges[out_index + 1u] =
        vectorised(uvec4(expand4(bits >> 16), expand4(bits >> 20), expand4(bits >> 24), expand4(bits >> 28)));
}

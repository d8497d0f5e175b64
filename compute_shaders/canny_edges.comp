#version 460
// Final binary edge image from the strong bit plane: 255 for edge pixels, else 0,
// four 8-bit pixels per word.
layout(local_size_x = 64, local_size_y = 4) in;

layout(std430, binding = 0) readonly buffer Planes { uint planes[]; };
layout(std430, binding = 1) writeonly buffer Edges { uint edges[]; };

layout(push_constant) uniform Params {
  ivec4 rect;  // pixels
  int width;
  int height;
  int stride;
  int plane_words;
} pc;

void main() {
  int x = pc.rect.x + int(gl_GlobalInvocationID.x) * 4;
  int y = pc.rect.y + int(gl_GlobalInvocationID.y);
  if (x >= pc.rect.z || y >= pc.rect.w) return;
  uint bits = (planes[uint(y * pc.plane_words + x / 32)] >> uint(x & 31)) & 0xFu;
  // Spread bit i to byte i, then scale each byte to 255.
  uint bytes = (bits & 1u) | ((bits & 2u) << 7) | ((bits & 4u) << 14) | ((bits & 8u) << 21);
  edges[uint(y * pc.stride + x) >> 2] = bytes * 255u;
}

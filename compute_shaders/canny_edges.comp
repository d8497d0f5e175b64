#version 460
// Final binary edge image: 255 where the class map is strong, 0 elsewhere.
layout(local_size_x = 16, local_size_y = 4) in;

layout(std430, binding = 0) readonly buffer Classes { uint classes[]; };
layout(std430, binding = 1) writeonly buffer Edges { uint edges[]; };

layout(push_constant) uniform Params {
  ivec4 rect;  // pixels
  int width;
  int height;
  int stride;
} pc;

void main() {
  int x = pc.rect.x + int(gl_GlobalInvocationID.x) * 4;
  int y = pc.rect.y + int(gl_GlobalInvocationID.y);
  if (x >= pc.rect.z || y >= pc.rect.w) return;
  uint i = uint(y * pc.stride + x) >> 2;
  edges[i] = ((classes[i] >> 1) & 0x01010101u) * 255u;
}

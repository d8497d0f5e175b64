#version 460
// Test shader: values[y * width + x] = the 8-bit texel at (x, y), through a sampler.
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D image;
layout(std430, binding = 1) writeonly buffer Out { uint values[]; };
layout(push_constant) uniform Params { int width; int height; } pc;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x >= pc.width || p.y >= pc.height) return;
  values[p.y * pc.width + p.x] = uint(texelFetch(image, p, 0).r * 255.0 + 0.5);
}

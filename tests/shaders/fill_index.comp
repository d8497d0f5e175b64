#version 460
// Test shader: data[i] = value + i.
layout(local_size_x = 64) in;
layout(std430, binding = 0) writeonly buffer Data { uint data[]; };
layout(push_constant) uniform Params { uint count; uint value; } pc;
void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i < pc.count) data[i] = pc.value + i;
}

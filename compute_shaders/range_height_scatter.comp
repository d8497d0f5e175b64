#version 460
// Range sensor -> height map (thesis 5.2), first half: every depth pixel becomes a
// world point, and its cell keeps the highest z through an atomic max on the float's
// ordered bits. Cells persist across frames, so the map accumulates as the sensor
// moves. 0 marks a cell nothing has fallen in.

layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Depth { float depth[]; };
layout(std430, binding = 1) buffer Cells { uint cells[]; };

layout(push_constant) uniform Params {
  mat4 sensor_to_world;
  vec4 intrinsics;  // fx, fy, cx, cy
  vec4 grid;        // origin x, origin y, resolution, unused
  ivec4 sizes;      // image width, height; grid rows, cols
  vec2 range;       // returns kept: [min, max] metres
} pc;

// Monotone in the float's value: negative floats flip every bit, others the sign bit.
uint orderedBits(float f) {
  uint bits = floatBitsToUint(f);
  return (bits & 0x80000000u) != 0u ? ~bits : bits | 0x80000000u;
}

void main() {
  int pixel = int(gl_GlobalInvocationID.x);
  if (pixel >= pc.sizes.x * pc.sizes.y) return;
  float d = depth[pixel];
  if (isnan(d) || isinf(d) || d < pc.range.x || d > pc.range.y) return;
  int u = pixel % pc.sizes.x, v = pixel / pc.sizes.x;
  vec3 in_camera = vec3((float(u) - pc.intrinsics.z) / pc.intrinsics.x * d, (float(v) - pc.intrinsics.w) / pc.intrinsics.y * d, d);
  vec3 world = (pc.sensor_to_world * vec4(in_camera, 1.0)).xyz;
  ivec2 cell = ivec2(floor((world.xy - pc.grid.xy) / pc.grid.z));  // (col, row)
  if (cell.x < 0 || cell.y < 0 || cell.x >= pc.sizes.w || cell.y >= pc.sizes.z) return;
  atomicMax(cells[cell.y * pc.sizes.w + cell.x], orderedBits(world.z));
}

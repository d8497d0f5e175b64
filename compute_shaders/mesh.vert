#version 460
// Model vertices to clip space for the raster passes (perspective views matching
// OpenCV's projection, or orthographic top-down views).
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 uv;

layout(push_constant) uniform Draw {
  mat4 clip_from_model;
  vec4 light;       // xyz: unit direction towards the light in the model frame; w: ambient share
  vec4 base_color;
  uvec4 info;       // x: object id (0 is the background), y: 1 when textured
} draw;

layout(location = 0) out vec3 model_normal;
layout(location = 1) out vec2 tex_coord;

void main() {
  gl_Position = draw.clip_from_model * vec4(position, 1.0);
  model_normal = normal;
  tex_coord = uv;
}

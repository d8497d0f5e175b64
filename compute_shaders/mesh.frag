#version 460
// Textured, Lambert-shaded colour (two-sided, so open meshes look solid) and the
// object id of each fragment.
layout(push_constant) uniform Draw {
  mat4 clip_from_model;
  vec4 light;
  vec4 base_color;
  uvec4 info;
} draw;

layout(set = 0, binding = 0) uniform sampler2D albedo;

layout(location = 0) in vec3 model_normal;
layout(location = 1) in vec2 tex_coord;
layout(location = 0) out vec4 colour;
layout(location = 1) out uint object_id;

void main() {
  vec4 base = draw.base_color * (draw.info.y != 0u ? texture(albedo, tex_coord) : vec4(1.0));
  float diffuse = abs(dot(normalize(model_normal), draw.light.xyz));
  colour = vec4(base.rgb * (draw.light.w + (1.0 - draw.light.w) * diffuse), base.a);
  object_id = draw.info.x;
}

#version 460
// Test shader: one triangle from gl_VertexIndex at a push-constant depth.
layout(push_constant) uniform Params { vec4 colour; float depth; } pc;
void main() {
  const vec2 corners[3] = vec2[](vec2(-0.5, -0.5), vec2(0.5, -0.5), vec2(0.0, 0.5));
  gl_Position = vec4(corners[gl_VertexIndex], pc.depth, 1.0);
}

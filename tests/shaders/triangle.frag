#version 460
layout(push_constant) uniform Params { vec4 colour; float depth; } pc;
layout(location = 0) out vec4 colour;
void main() { colour = pc.colour; }

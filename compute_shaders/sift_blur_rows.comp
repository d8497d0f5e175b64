#version 460
// Horizontal half of a float Gaussian (cv::GaussianBlur on CV_32F: BORDER_REFLECT_101,
// radius fixed per pipeline). Four neighbouring outputs per invocation share the
// loaded window.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "sift_common.glsl"
layout(local_size_x = 16, local_size_y = 4) in;

const int MAX_RADIUS = 24;
const int OUTPUTS = 4;
layout(constant_id = 0) const int RADIUS = 4;

layout(binding = 0) uniform samplerBuffer src;
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };

layout(push_constant) uniform Params {
  int src_offset, dst_offset;
  int width, height;
  float weights[MAX_RADIUS + 1];  // centre first
} pc;

void main() {
  const int x0 = int(gl_GlobalInvocationID.x) * OUTPUTS, y = int(gl_GlobalInvocationID.y);
  if (x0 >= pc.width || y >= pc.height) return;
  const int row = pc.src_offset + y * pc.width;
  float window[2 * RADIUS + OUTPUTS];
  [[unroll]] for (int k = 0; k < 2 * RADIUS + OUTPUTS; ++k)
    window[k] = texelFetch(src, row + reflect101(x0 - RADIUS + k, pc.width)).r;
  [[unroll]] for (int o = 0; o < OUTPUTS; ++o) {
    float sum = window[o + RADIUS] * pc.weights[0];
    [[unroll]] for (int k = 1; k <= RADIUS; ++k) sum += (window[o + RADIUS - k] + window[o + RADIUS + k]) * pc.weights[k];
    if (x0 + o < pc.width) dst[pc.dst_offset + y * pc.width + x0 + o] = sum;
  }
}

#version 460
// Vertical half of the float Gaussian, writing one pyramid layer and, when asked, the
// difference of Gaussians against the layer below it (cv::SIFT's DoG, layer i+1 - i).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "sift_common.glsl"
layout(local_size_x = 16, local_size_y = 4) in;

const int MAX_RADIUS = 24;
const int OUTPUTS = 4;
layout(constant_id = 0) const int RADIUS = 4;

layout(binding = 0) uniform samplerBuffer src;  // the rows pass's result
layout(std430, binding = 1) buffer Pyramid { float pyramid[]; };
layout(std430, binding = 2) writeonly buffer Dog { float dog[]; };

layout(push_constant) uniform Params {
  int dst_offset;   // into the pyramid
  int below_offset; // the layer below in the pyramid, or -1: no DoG
  int dog_offset;
  int width, height;
  float weights[MAX_RADIUS + 1];
} pc;

void main() {
  const int x = int(gl_GlobalInvocationID.x), y0 = int(gl_GlobalInvocationID.y) * OUTPUTS;
  if (x >= pc.width || y0 >= pc.height) return;
  float window[2 * RADIUS + OUTPUTS];
  [[unroll]] for (int k = 0; k < 2 * RADIUS + OUTPUTS; ++k)
    window[k] = texelFetch(src, reflect101(y0 - RADIUS + k, pc.height) * pc.width + x).r;
  [[unroll]] for (int o = 0; o < OUTPUTS; ++o) {
    const int y = y0 + o;
    if (y >= pc.height) break;
    float sum = window[o + RADIUS] * pc.weights[0];
    [[unroll]] for (int k = 1; k <= RADIUS; ++k) sum += (window[o + RADIUS - k] + window[o + RADIUS + k]) * pc.weights[k];
    const int i = y * pc.width + x;
    pyramid[pc.dst_offset + i] = sum;
    if (pc.below_offset >= 0) dog[pc.dog_offset + i] = sum - pyramid[pc.below_offset + i];
  }
}

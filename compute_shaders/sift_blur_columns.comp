#version 460
#extension GL_EXT_samplerless_texture_functions : require  // texel buffers without a sampler
// Vertical half of the float Gaussian, four columns by eight rows per invocation,
// writing one pyramid layer and, when asked, the difference of Gaussians against the
// layer below it (cv::SIFT's DoG, layer i+1 - i). Padding columns are filtered too,
// harmlessly: nothing reads them. The interior and the border rows are separate
// dispatches of separate pipelines (BORDER), since lavapipe runs both sides of a branch.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "sift_common.glsl"
layout(local_size_x = 16, local_size_y = 4) in;

const int MAX_RADIUS = 23;
const int OUTPUTS = 8;
layout(constant_id = 0) const int RADIUS = 4;
layout(constant_id = 1) const bool BORDER = false;  // reflect at the edges; false: the interior only

layout(binding = 0) uniform textureBuffer src4;      // the rows pass's result, RGBA32F
layout(binding = 1) uniform textureBuffer pyramid4;  // the layer below, RGBA32F
layout(std430, binding = 2) writeonly buffer Pyramid { vec4 pyramid[]; };
layout(std430, binding = 3) writeonly buffer Dog { vec4 dog[]; };

layout(push_constant) uniform Params {
  int dst_offset;    // into the pyramid
  int below_offset;  // the layer below in the pyramid, or -1: no DoG
  int dog_offset;
  int height, stride;
  // This dispatch's invocation rows (groups of OUTPUTS): first + y, then skip more from
  // skip_from on (the border pipeline steps over the interior that way).
  int first, skip_from, skip;
  float weights[MAX_RADIUS + 1];
} pc;

void main() {
  int block = pc.first + int(gl_GlobalInvocationID.y);
  block += block >= pc.skip_from ? pc.skip : 0;
  const int x = int(gl_GlobalInvocationID.x) * 4, y0 = block * OUTPUTS;
  if (x >= pc.stride || y0 >= pc.height) return;
  vec4 window[2 * RADIUS + OUTPUTS];
  if (!BORDER) {
    [[unroll]] for (int k = 0; k < 2 * RADIUS + OUTPUTS; ++k) window[k] = texelFetch(src4, ((y0 - RADIUS + k) * pc.stride + x) / 4);
  } else {
    [[unroll]] for (int k = 0; k < 2 * RADIUS + OUTPUTS; ++k)
      window[k] = texelFetch(src4, (reflect101(y0 - RADIUS + k, pc.height) * pc.stride + x) / 4);
  }
  [[unroll]] for (int o = 0; o < OUTPUTS; ++o) {
    const int y = y0 + o;
    if (y >= pc.height) break;
    vec4 sum = window[o + RADIUS] * pc.weights[0];
    [[unroll]] for (int k = 1; k <= RADIUS; ++k) sum += (window[o + RADIUS - k] + window[o + RADIUS + k]) * pc.weights[k];
    const int i = (y * pc.stride + x) / 4;
    pyramid[pc.dst_offset / 4 + i] = sum;
    if (pc.below_offset >= 0) dog[pc.dog_offset / 4 + i] = sum - texelFetch(pyramid4, pc.below_offset / 4 + i);
  }
}

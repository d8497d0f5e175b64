#version 460
#extension GL_EXT_samplerless_texture_functions : require  // texel buffers without a sampler
// Horizontal half of a float Gaussian (cv::GaussianBlur on CV_32F: BORDER_REFLECT_101,
// radius fixed per pipeline). Eight neighbouring outputs per invocation share one
// window. Rows are padded to a multiple of eight floats so that the interior loads
// four floats at a time, aligned. The interior and the border columns are separate
// dispatches of separate pipelines (BORDER): lavapipe runs both sides of a branch, and
// a border test here doubled the pass's time.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "sift_common.glsl"
layout(local_size_x = 16, local_size_y = 4) in;

const int MAX_RADIUS = 23;
const int OUTPUTS = 8;
layout(constant_id = 0) const int RADIUS = 4;
layout(constant_id = 1) const bool BORDER = false;  // reflect at the edges; false: the interior only
const int LEAD = (RADIUS + 3) / 4 * 4;               // window start: x0 - LEAD, aligned
const int VECTORS = (LEAD + OUTPUTS + RADIUS + 3) / 4;

layout(binding = 0) uniform textureBuffer src;   // R32F view (border path)
layout(binding = 1) uniform textureBuffer src4;  // RGBA32F view of the same buffer
layout(std430, binding = 2) writeonly buffer Dst { vec4 dst[]; };

layout(push_constant) uniform Params {
  int src_offset, dst_offset;  // floats, multiples of 8
  int width, height, stride;
  // This dispatch's invocation columns (groups of OUTPUTS): first + x, then skip more
  // from skip_from on (the border pipeline steps over the interior that way).
  int first, skip_from, skip;
  float weights[MAX_RADIUS + 1];  // centre first
} pc;

void main() {
  int column = pc.first + int(gl_GlobalInvocationID.x);
  column += column >= pc.skip_from ? pc.skip : 0;
  const int x0 = column * OUTPUTS, y = int(gl_GlobalInvocationID.y);
  if (x0 >= pc.width || y >= pc.height) return;
  const int row = pc.src_offset + y * pc.stride;
  float window[4 * VECTORS];
  if (!BORDER) {
    [[unroll]] for (int v = 0; v < VECTORS; ++v) {
      const vec4 t = texelFetch(src4, (row + x0 - LEAD) / 4 + v);
      window[4 * v] = t.x, window[4 * v + 1] = t.y, window[4 * v + 2] = t.z, window[4 * v + 3] = t.w;
    }
  } else {
    [[unroll]] for (int k = 0; k < 4 * VECTORS; ++k) window[k] = texelFetch(src, row + reflect101(x0 - LEAD + k, pc.width)).r;
  }
  float out_values[OUTPUTS];
  [[unroll]] for (int o = 0; o < OUTPUTS; ++o) {
    float sum = window[LEAD + o] * pc.weights[0];
    [[unroll]] for (int k = 1; k <= RADIUS; ++k) sum += (window[LEAD + o - k] + window[LEAD + o + k]) * pc.weights[k];
    out_values[o] = sum;
  }
  const int at = (pc.dst_offset + y * pc.stride + x0) / 4;
  dst[at] = vec4(out_values[0], out_values[1], out_values[2], out_values[3]);
  dst[at + 1] = vec4(out_values[4], out_values[5], out_values[6], out_values[7]);
}

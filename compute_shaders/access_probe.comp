#version 460
#extension GL_EXT_samplerless_texture_functions : require  // texel buffers without a sampler
#extension GL_EXT_control_flow_attributes : require
// `sensable bench access`: what a 16-byte load costs on this device as a texel fetch
// and as a storage-buffer load, beside a pass that makes the same stores and the same
// arithmetic from no loads at all. Each invocation sums a window of TAPS vec4s for
// OUTPUTS neighbouring outputs, the shape of the image passes' row windows.
layout(local_size_x = 64) in;

layout(constant_id = 0) const int FORM = 0;  // 0: no loads, 1: texel fetches, 2: storage-buffer loads
const int OUTPUTS = 2;
const int TAPS = 5;
const int WINDOW = OUTPUTS + TAPS - 1;

layout(binding = 0) uniform textureBuffer src_texels;  // RGBA32F view of the source
layout(std430, binding = 1) readonly buffer Src { vec4 src[]; };
layout(std430, binding = 2) writeonly buffer Dst { vec4 dst[]; };

layout(push_constant) uniform Params {
  int count;  // output vec4s; the source holds count + TAPS - 1
} pc;

void main() {
  const int first = int(gl_GlobalInvocationID.x) * OUTPUTS;
  if (first >= pc.count) return;
  vec4 window[WINDOW];
  [[unroll]] for (int k = 0; k < WINDOW; ++k) {
    if (FORM == 0) window[k] = vec4(float(first + k));
    else if (FORM == 1) window[k] = texelFetch(src_texels, first + k);
    else window[k] = src[first + k];
  }
  [[unroll]] for (int o = 0; o < OUTPUTS; ++o) {
    vec4 sum = window[o];
    [[unroll]] for (int k = 1; k < TAPS; ++k) sum += window[o + k];
    if (first + o < pc.count) dst[first + o] = sum;
  }
}

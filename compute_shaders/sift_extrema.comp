#version 460
#extension GL_EXT_samplerless_texture_functions : require  // texel buffers without a sampler
// Scale-space extrema of one octave's difference of Gaussians (cv::SIFT's test: above
// the pre-threshold in magnitude and at least as large, or as small, as all 26
// neighbours). Four neighbouring pixels per invocation, compared as vectors and
// without branches, since CPU devices run both sides of a branch. The pixels that
// pass are appended to a list for sift_refine through an atomic counter, which also
// sizes that pass's indirect dispatch.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "sift_common.glsl"
layout(local_size_x = 16, local_size_y = 4) in;

layout(binding = 0) uniform textureBuffer dog4;  // RGBA32F
layout(std430, binding = 1) buffer Found {
  uint count;
  uint pad0, pad1, pad2;
  uvec2 found[];  // x | y << 16, layer | octave << 8
};
layout(std430, binding = 2) buffer Args { uint groups_x, groups_y, groups_z; };

layout(push_constant) uniform Params {
  int dog_offset;  // this octave's DoG layer 0 (a multiple of 8)
  int width, height, stride;
  int octave;
  float threshold;  // on |DoG|, in 0..255 units
  uint capacity;
} pc;

const int BORDER = 5;  // SIFT_IMG_BORDER

void main() {
  const int x = int(gl_GlobalInvocationID.x) * 4, r = int(gl_GlobalInvocationID.y) + BORDER;
  const int layer = int(gl_GlobalInvocationID.z) + 1;
  if (x >= pc.width - BORDER || r >= pc.height - BORDER) return;
  vec4 highest = vec4(-1e30), lowest = vec4(1e30), v = vec4(0);
  [[unroll]] for (int dl = -1; dl <= 1; ++dl)
    [[unroll]] for (int dr = -1; dr <= 1; ++dr) {
      const int at = (pc.dog_offset + ((layer + dl) * pc.height + r + dr) * pc.stride + x) / 4;
      const vec4 a = texelFetch(dog4, at - 1), b = texelFetch(dog4, at), c = texelFetch(dog4, at + 1);
      const vec4 left = vec4(a.w, b.xyz), right = vec4(b.yzw, c.x);
      highest = max(highest, max(left, right));
      lowest = min(lowest, min(left, right));
      if (dl == 0 && dr == 0) {
        v = b;
      } else {
        highest = max(highest, b);
        lowest = min(lowest, b);
      }
    }
  const bvec4 inside = bvec4(x >= BORDER, x + 1 >= BORDER && x + 1 < pc.width - BORDER, x + 2 >= BORDER && x + 2 < pc.width - BORDER,
                             x + 3 < pc.width - BORDER);
  const bvec4 peak = bvec4(uvec4(greaterThan(v, vec4(pc.threshold))) & uvec4(greaterThanEqual(v, highest)));
  const bvec4 pit = bvec4(uvec4(lessThan(v, vec4(-pc.threshold))) & uvec4(lessThanEqual(v, lowest)));
  const bvec4 hit = bvec4(uvec4(inside) & (uvec4(peak) | uvec4(pit)));
  if (!any(hit)) return;
  [[unroll]] for (int i = 0; i < 4; ++i) {
    if (!hit[i]) continue;
    const uint index = atomicAdd(count, 1u);
    if (index >= pc.capacity) continue;
    atomicMax(groups_x, index / 64u + 1u);
    found[index] = uvec2(uint(x + i) | uint(r) << 16, uint(layer) | uint(pc.octave) << 8);
  }
}

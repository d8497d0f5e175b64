#version 460
#extension GL_EXT_samplerless_texture_functions : require  // texel buffers without a sampler
// The extrema sift_extrema found, refined as in Lowe (2004) and cv::SIFT: up to five
// Newton steps on the 3D quadratic (moving to a neighbouring sample when the offset
// exceeds half a sample), then the contrast and edge-response (principal curvature
// ratio) rejections. Survivors are appended through an atomic counter, which also
// sizes the indirect dispatch of the orientation pass.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "sift_common.glsl"
layout(local_size_x = 64) in;

layout(binding = 0) uniform textureBuffer dog;  // R32F
layout(std430, binding = 3) readonly buffer Found {
  uint found_count;
  uint pad3, pad4, pad5;
  uvec2 found[];
};
layout(std430, binding = 4) readonly buffer Octaves { SiftOctave octaves[]; };
layout(std430, binding = 1) buffer Candidates {
  uint count;
  uint pad0, pad1, pad2;
  SiftCandidate candidates[];
};
layout(std430, binding = 2) buffer Args { uint groups_x, groups_y, groups_z; };

layout(push_constant) uniform Params {
  int layers;          // DoG layers searched: 1..layers (cv::SIFT nOctaveLayers)
  float contrast;      // cv::SIFT contrastThreshold
  float edge;          // cv::SIFT edgeThreshold
  float sigma;
  uint capacity;       // of `candidates`
  uint found_capacity;
} pc;

int dog_offset, width, height, stride;  // of the extremum's octave

const int BORDER = 5;  // SIFT_IMG_BORDER
const float IMG_SCALE = 1.0 / 255.0;

float D(int layer, int r, int c) { return texelFetch(dog, dog_offset + (layer * height + r) * stride + c).r; }

vec3 gradientAt(int l, int r, int c) {
  const float s = IMG_SCALE * 0.5;
  return vec3((D(l, r, c + 1) - D(l, r, c - 1)) * s, (D(l, r + 1, c) - D(l, r - 1, c)) * s,
              (D(l + 1, r, c) - D(l - 1, r, c)) * s);
}

void main() {
  const uint item = gl_GlobalInvocationID.x;
  if (item >= min(found_count, pc.found_capacity)) return;
  const uvec2 f = found[item];
  const int octave = int(f.y >> 8);
  const SiftOctave o = octaves[octave];
  width = o.width, height = o.height, stride = o.stride;
  dog_offset = o.dog_offset;
  int layer = int(f.y & 255u), r = int(f.x >> 16), c = int(f.x & 65535u);
  vec3 offset = vec3(0);  // (column, row, layer)
  bool converged = false;
  for (int step = 0; step < 5; ++step) {
    const vec3 g = gradientAt(layer, r, c);
    const float v2 = D(layer, r, c) * 2;
    const float dxx = (D(layer, r, c + 1) + D(layer, r, c - 1) - v2) * IMG_SCALE;
    const float dyy = (D(layer, r + 1, c) + D(layer, r - 1, c) - v2) * IMG_SCALE;
    const float dss = (D(layer + 1, r, c) + D(layer - 1, r, c) - v2) * IMG_SCALE;
    const float q = IMG_SCALE * 0.25;
    const float dxy = (D(layer, r + 1, c + 1) - D(layer, r + 1, c - 1) - D(layer, r - 1, c + 1) + D(layer, r - 1, c - 1)) * q;
    const float dxs = (D(layer + 1, r, c + 1) - D(layer + 1, r, c - 1) - D(layer - 1, r, c + 1) + D(layer - 1, r, c - 1)) * q;
    const float dys = (D(layer + 1, r + 1, c) - D(layer + 1, r - 1, c) - D(layer - 1, r + 1, c) + D(layer - 1, r - 1, c)) * q;
    const mat3 H = mat3(dxx, dxy, dxs, dxy, dyy, dys, dxs, dys, dss);
    // A singular Hessian: cv::Matx::solve yields zero, which ends the steps where they are.
    offset = determinant(H) == 0 ? vec3(0) : -(inverse(H) * g);
    if (all(lessThan(abs(offset), vec3(0.5)))) { converged = true; break; }
    if (any(greaterThan(abs(offset), vec3(1e6)))) return;
    c += int(roundEven(offset.x));
    r += int(roundEven(offset.y));
    layer += int(roundEven(offset.z));
    if (layer < 1 || layer > pc.layers || c < BORDER || c >= width - BORDER || r < BORDER || r >= height - BORDER) return;
  }
  if (!converged) return;

  const float contrast = D(layer, r, c) * IMG_SCALE + dot(gradientAt(layer, r, c), offset) * 0.5;
  if (abs(contrast) * pc.layers < pc.contrast) return;
  const float v2 = D(layer, r, c) * 2;
  const float dxx = (D(layer, r, c + 1) + D(layer, r, c - 1) - v2) * IMG_SCALE;
  const float dyy = (D(layer, r + 1, c) + D(layer, r - 1, c) - v2) * IMG_SCALE;
  const float dxy = (D(layer, r + 1, c + 1) - D(layer, r + 1, c - 1) - D(layer, r - 1, c + 1) + D(layer, r - 1, c - 1)) * IMG_SCALE * 0.25;
  const float tr = dxx + dyy, det = dxx * dyy - dxy * dxy;
  if (det <= 0 || tr * tr * pc.edge >= (pc.edge + 1) * (pc.edge + 1) * det) return;

  const uint index = atomicAdd(count, 1u);
  if (index >= pc.capacity) return;
  atomicMax(groups_x, index / 64u + 1u);
  candidates[index].where = vec4(c + offset.x, r + offset.y, pc.sigma * exp2((layer + offset.z) / pc.layers), abs(contrast));
  candidates[index].cell = ivec4(octave, layer, c, r);
}

#version 460
// Scale-space extrema of one octave's difference of Gaussians, refined as in Lowe
// (2004) and cv::SIFT: a 26-neighbour test, up to five Newton steps on the 3D
// quadratic (moving to a neighbouring sample when the offset exceeds half a sample),
// then the contrast and edge-response (principal curvature ratio) rejections.
// Survivors are appended through an atomic counter, which also sizes the indirect
// dispatch of the orientation pass.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "sift_common.glsl"
layout(local_size_x = 16, local_size_y = 4) in;

layout(std430, binding = 0) readonly buffer Dog { float dog[]; };
layout(std430, binding = 1) buffer Candidates {
  uint count;
  uint pad0, pad1, pad2;
  SiftCandidate candidates[];
};
layout(std430, binding = 2) buffer Args { uint groups_x, groups_y, groups_z; };

layout(push_constant) uniform Params {
  int dog_offset;  // this octave's DoG layer 0
  int width, height;
  int octave;
  int layers;          // DoG layers searched: 1..layers (cv::SIFT nOctaveLayers)
  float threshold;     // pre-test on |DoG|, in 0..255 units
  float contrast;      // cv::SIFT contrastThreshold
  float edge;          // cv::SIFT edgeThreshold
  float sigma;
  uint capacity;
} pc;

const int BORDER = 5;  // SIFT_IMG_BORDER
const float IMG_SCALE = 1.0 / 255.0;

float D(int layer, int r, int c) { return dog[pc.dog_offset + (layer * pc.height + r) * pc.width + c]; }

bool isExtremum(int layer, int r, int c, float v) {
  if (v > 0) {
    [[unroll]] for (int dl = -1; dl <= 1; ++dl)
      [[unroll]] for (int dr = -1; dr <= 1; ++dr)
        [[unroll]] for (int dc = -1; dc <= 1; ++dc)
          if (D(layer + dl, r + dr, c + dc) > v) return false;
  } else {
    [[unroll]] for (int dl = -1; dl <= 1; ++dl)
      [[unroll]] for (int dr = -1; dr <= 1; ++dr)
        [[unroll]] for (int dc = -1; dc <= 1; ++dc)
          if (D(layer + dl, r + dr, c + dc) < v) return false;
  }
  return true;
}

vec3 gradientAt(int l, int r, int c) {
  const float s = IMG_SCALE * 0.5;
  return vec3((D(l, r, c + 1) - D(l, r, c - 1)) * s, (D(l, r + 1, c) - D(l, r - 1, c)) * s,
              (D(l + 1, r, c) - D(l - 1, r, c)) * s);
}

void main() {
  const int c0 = int(gl_GlobalInvocationID.x) + BORDER, r0 = int(gl_GlobalInvocationID.y) + BORDER;
  const int layer0 = int(gl_GlobalInvocationID.z) + 1;
  if (c0 >= pc.width - BORDER || r0 >= pc.height - BORDER) return;
  const float v0 = D(layer0, r0, c0);
  if (abs(v0) <= pc.threshold || !isExtremum(layer0, r0, c0, v0)) return;

  int layer = layer0, r = r0, c = c0;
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
    if (layer < 1 || layer > pc.layers || c < BORDER || c >= pc.width - BORDER || r < BORDER || r >= pc.height - BORDER) return;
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
  candidates[index].cell = ivec4(pc.octave, layer, c, r);
}

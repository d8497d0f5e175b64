#version 460
#extension GL_EXT_samplerless_texture_functions : require  // texel buffers without a sampler
// Dominant orientations of each refined extremum (Lowe 2004 §5, as cv::SIFT): a
// 36-bin histogram of gradient directions in a Gaussian window of 1.5 sigma, weighted
// by magnitude, smoothed by [1 4 6 4 1]/16; every local peak within 80 % of the
// highest becomes a keypoint, its angle interpolated by a parabola through the peak.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "sift_common.glsl"
layout(local_size_x = 64) in;

layout(binding = 0) uniform textureBuffer pyramid;  // R32F
layout(std430, binding = 1) readonly buffer Candidates {
  uint candidate_count;
  uint pad0, pad1, pad2;
  SiftCandidate candidates[];
};
layout(std430, binding = 2) readonly buffer Octaves { SiftOctave octaves[]; };
layout(std430, binding = 3) buffer Oriented {
  uint count;
  uint pad3, pad4, pad5;
  SiftOriented oriented[];
};
layout(std430, binding = 4) buffer Args { uint groups_x, groups_y, groups_z; };

layout(push_constant) uniform Params {
  uint capacity;     // of `oriented`
  uint candidate_capacity;
  int layers_per_octave;  // Gaussian layers stored per octave (nOctaveLayers + 3)
} pc;

const int BINS = 36;
const float PEAK_RATIO = 0.8;

void main() {
  const uint index = gl_GlobalInvocationID.x;
  if (index >= min(candidate_count, pc.candidate_capacity)) return;
  const SiftCandidate k = candidates[index];
  const SiftOctave o = octaves[k.cell.x];
  const int base = o.offset + k.cell.y * o.stride * o.height;
  const float scale = k.where.z;
  const int radius = int(roundEven(4.5 * scale));
  const float weight_scale = -1.0 / (2.0 * (1.5 * scale) * (1.5 * scale));
  const int cx = k.cell.z, cy = k.cell.w;

  float raw[BINS];
  [[unroll]] for (int b = 0; b < BINS; ++b) raw[b] = 0;
  for (int i = -radius; i <= radius; ++i) {
    const int y = cy + i;
    if (y <= 0 || y >= o.height - 1) continue;
    for (int j = -radius; j <= radius; ++j) {
      const int x = cx + j;
      if (x <= 0 || x >= o.width - 1) continue;
      const int p = base + y * o.stride + x;
      const float dx = texelFetch(pyramid, p + 1).r - texelFetch(pyramid, p - 1).r;
      const float dy = texelFetch(pyramid, p - o.stride).r - texelFetch(pyramid, p + o.stride).r;
      const float w = exp(float(i * i + j * j) * weight_scale);
      int bin = int(roundEven(fastAtan2Deg(dy, dx) * (BINS / 360.0)));
      bin = bin >= BINS ? bin - BINS : bin < 0 ? bin + BINS : bin;
      raw[bin] += w * sqrt(dx * dx + dy * dy);
    }
  }
  float hist[BINS];
  float highest = 0;
  [[unroll]] for (int b = 0; b < BINS; ++b) {
    hist[b] = (raw[(b + BINS - 2) % BINS] + raw[(b + 2) % BINS]) * (1.0 / 16) +
              (raw[(b + BINS - 1) % BINS] + raw[(b + 1) % BINS]) * (4.0 / 16) + raw[b] * (6.0 / 16);
    highest = max(highest, hist[b]);
  }
  const float floor_value = highest * PEAK_RATIO;
  [[unroll]] for (int b = 0; b < BINS; ++b) {
    const float l = hist[(b + BINS - 1) % BINS], r = hist[(b + 1) % BINS], h = hist[b];
    if (!(h > l && h > r && h >= floor_value)) continue;
    float bin = b + 0.5 * (l - r) / (l - 2 * h + r);
    bin = bin < 0 ? bin + BINS : bin >= BINS ? bin - BINS : bin;
    const uint slot = atomicAdd(count, 1u);
    if (slot >= pc.capacity) continue;
    atomicMax(groups_x, slot / 64u + 1u);
    oriented[slot].where = k.where;
    oriented[slot].extra = vec4(bin * (360.0 / BINS), float(k.cell.x), float(k.cell.y), 0);
  }
}

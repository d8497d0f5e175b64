#version 460
#extension GL_EXT_samplerless_texture_functions : require  // texel buffers without a sampler
// 128-D SIFT descriptors (Lowe 2004 §6, as cv::SIFT): gradients in a window rotated to
// the keypoint's orientation, weighted by a Gaussian of half the window, spread by
// trilinear interpolation into 4 x 4 cells of 8 orientation bins; then normalised,
// clamped at 0.2, renormalised and scaled by 512 to bytes.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "sift_common.glsl"
layout(local_size_x = 64) in;

layout(binding = 0) uniform textureBuffer pyramid;  // R32F
layout(std430, binding = 1) readonly buffer Oriented {
  uint oriented_count;
  uint pad0, pad1, pad2;
  SiftOriented oriented[];
};
layout(std430, binding = 2) readonly buffer Octaves { SiftOctave octaves[]; };
layout(std430, binding = 3) writeonly buffer Descriptors { uint descriptors[]; };  // 32 words (128 bytes) per keypoint

layout(push_constant) uniform Params {
  uint capacity;
} pc;

const int D = 4;   // cells per side
const int N = 8;   // orientation bins per cell
const int ROW = N + 2;           // bins per cell, with wrap-around padding
const int CELLS = D + 2;         // cells per side, with a border for the interpolation
const float CELL_SIGMAS = 3.0;   // SIFT_DESCR_SCL_FCTR
const float CLAMP = 0.2;         // SIFT_DESCR_MAG_THR

void main() {
  const uint index = gl_GlobalInvocationID.x;
  if (index >= min(oriented_count, pc.capacity)) return;
  const SiftOriented k = oriented[index];
  const SiftOctave o = octaves[int(k.extra.y)];
  const int base = o.offset + int(k.extra.z) * o.stride * o.height;
  const ivec2 centre = ivec2(roundEven(k.where.xy));
  const float angle = radians(k.extra.x);
  const float cell_width = CELL_SIGMAS * k.where.z;
  int radius = int(roundEven(cell_width * 1.4142135623730951 * (D + 1) * 0.5));
  radius = min(radius, int(sqrt(float(o.width * o.width + o.height * o.height))));
  const float cos_t = cos(angle) / cell_width, sin_t = sin(angle) / cell_width;
  const float weight_scale = -1.0 / (D * D * 0.5);
  const float bins_per_degree = N / 360.0;

  float hist[CELLS * CELLS * ROW];
  [[unroll]] for (int i = 0; i < CELLS * CELLS * ROW; ++i) hist[i] = 0;
  for (int i = -radius; i <= radius; ++i) {
    const int y = centre.y + i;
    if (y <= 0 || y >= o.height - 1) continue;
    for (int j = -radius; j <= radius; ++j) {
      const float c_rot = j * cos_t - i * sin_t, r_rot = j * sin_t + i * cos_t;
      float rbin = r_rot + D / 2 - 0.5, cbin = c_rot + D / 2 - 0.5;
      const int x = centre.x + j;
      if (!(rbin > -1 && rbin < D && cbin > -1 && cbin < D && x > 0 && x < o.width - 1)) continue;
      const int p = base + y * o.stride + x;
      const float dx = texelFetch(pyramid, p + 1).r - texelFetch(pyramid, p - 1).r;
      const float dy = texelFetch(pyramid, p - o.stride).r - texelFetch(pyramid, p + o.stride).r;
      const float mag = sqrt(dx * dx + dy * dy) * exp((c_rot * c_rot + r_rot * r_rot) * weight_scale);
      float obin = (fastAtan2Deg(dy, dx) - k.extra.x) * bins_per_degree;
      const int r0 = int(floor(rbin)), c0 = int(floor(cbin));
      int o0 = int(floor(obin));
      rbin -= r0, cbin -= c0, obin -= o0;
      o0 = o0 < 0 ? o0 + N : o0 >= N ? o0 - N : o0;
      const float v_r1 = mag * rbin, v_r0 = mag - v_r1;
      const float v_rc11 = v_r1 * cbin, v_rc10 = v_r1 - v_rc11, v_rc01 = v_r0 * cbin, v_rc00 = v_r0 - v_rc01;
      const int idx = ((r0 + 1) * CELLS + c0 + 1) * ROW + o0;
      hist[idx] += v_rc00 - v_rc00 * obin;
      hist[idx + 1] += v_rc00 * obin;
      hist[idx + ROW] += v_rc01 - v_rc01 * obin;
      hist[idx + ROW + 1] += v_rc01 * obin;
      hist[idx + CELLS * ROW] += v_rc10 - v_rc10 * obin;
      hist[idx + CELLS * ROW + 1] += v_rc10 * obin;
      hist[idx + (CELLS + 1) * ROW] += v_rc11 - v_rc11 * obin;
      hist[idx + (CELLS + 1) * ROW + 1] += v_rc11 * obin;
    }
  }
  // Fold the wrap-around bins, then Lowe's normalise-clamp-normalise.
  float values[D * D * N];
  float norm2 = 0;
  [[unroll]] for (int i = 0; i < D; ++i)
    [[unroll]] for (int j = 0; j < D; ++j) {
      const int idx = ((i + 1) * CELLS + j + 1) * ROW;
      [[unroll]] for (int b = 0; b < N; ++b) {
        float v = hist[idx + b];
        if (b < 2) v += hist[idx + N + b];
        values[(i * D + j) * N + b] = v;
        norm2 += v * v;
      }
    }
  const float limit = sqrt(norm2) * CLAMP;
  norm2 = 0;
  [[unroll]] for (int i = 0; i < D * D * N; ++i) {
    values[i] = min(values[i], limit);
    norm2 += values[i] * values[i];
  }
  const float scale = 512.0 / max(sqrt(norm2), 1.1920929e-7);
  [[unroll]] for (int w = 0; w < D * D * N / 4; ++w) {
    uint word = 0;
    [[unroll]] for (int b = 0; b < 4; ++b) word |= uint(clamp(roundEven(values[w * 4 + b] * scale), 0.0, 255.0)) << (8 * b);
    descriptors[index * 32u + uint(w)] = word;
  }
}

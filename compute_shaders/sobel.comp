#version 460
// 3x3 Sobel gradients with BORDER_REPLICATE, as cv::Canny computes them: dx and dy as
// signed 16-bit pairs (dx low, dy high) per pixel, and the L1 magnitude |dx| + |dy|
// as 16-bit values, two per word.
#extension GL_GOOGLE_include_directive : require
#include "packed_u8.glsl"

layout(local_size_x = 64, local_size_y = 4) in;

layout(std430, binding = 0) readonly buffer Src { uint src[]; };
layout(std430, binding = 1) writeonly buffer Gradient { uint gradient[]; };  // one word per pixel
layout(std430, binding = 2) writeonly buffer Magnitude { uint magnitude[]; };  // two pixels per word

layout(push_constant) uniform Params {
  ivec4 rect;
  int width;
  int height;
  int stride;  // bytes per row of the 8-bit source
} pc;

// Pixels x-1 .. x+4 of row y (clamped to the image).
void loadRow(int y, int x, out int v[6]) {
  uint row = uint(clamp(y, 0, pc.height - 1) * pc.stride);
  if (x >= 4 && x + 4 < pc.width) {
    uint w = (row + uint(x)) >> 2;
    uint left = src[w - 1u], mid = src[w], right = src[w + 1u];
    v[0] = int(left >> 24);
    for (int k = 0; k < 4; ++k) v[k + 1] = int(byteOf(mid, uint(k)));
    v[5] = int(right & 0xFFu);
  } else {
    for (int k = 0; k < 6; ++k) {
      uint o = row + uint(clamp(x - 1 + k, 0, pc.width - 1));
      v[k] = int(byteOf(src[o >> 2], o & 3u));
    }
  }
}

void main() {
  int x = pc.rect.x + int(gl_GlobalInvocationID.x) * 4;
  int y = pc.rect.y + int(gl_GlobalInvocationID.y);
  if (x >= pc.rect.z || y >= pc.rect.w) return;
  int a[6], b[6], c[6];
  loadRow(y - 1, x, a);
  loadRow(y, x, b);
  loadRow(y + 1, x, c);
  uint mags[4];
  for (int i = 0; i < 4; ++i) {
    int dx = (a[i + 2] - a[i]) + 2 * (b[i + 2] - b[i]) + (c[i + 2] - c[i]);
    int dy = (c[i] + 2 * c[i + 1] + c[i + 2]) - (a[i] + 2 * a[i + 1] + a[i + 2]);
    gradient[uint(y * pc.stride + x + i)] = (uint(dx) & 0xFFFFu) | (uint(dy) << 16);
    mags[i] = uint(abs(dx) + abs(dy));
  }
  uint m = uint(y * (pc.stride / 2) + x / 2);
  magnitude[m] = mags[0] | (mags[1] << 16);
  magnitude[m + 1u] = mags[2] | (mags[3] << 16);
}

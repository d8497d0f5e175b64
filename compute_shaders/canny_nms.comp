#version 460
// Canny non-maximum suppression and double threshold, following cv::Canny's rules:
// the gradient direction picks the neighbour pair (with OpenCV's tan(22.5°) sectors
// and its asymmetric > / >= tests), magnitudes outside the image count as zero, and
// the result is 0 (no edge), 1 (weak: above low) or 2 (strong: above high), four
// pixels per word.
#extension GL_GOOGLE_include_directive : require
#include "packed_u8.glsl"

layout(local_size_x = 16, local_size_y = 4) in;

layout(std430, binding = 0) readonly buffer Magnitude { uint magnitude[]; };
layout(std430, binding = 1) readonly buffer Gradient { uint gradient[]; };
layout(std430, binding = 2) writeonly buffer Classes { uint classes[]; };

layout(push_constant) uniform Params {
  ivec4 rect;
  int width;
  int height;
  int stride;  // pixels per row
  int low;     // floor(low threshold)
  int high;    // floor(high threshold)
} pc;

// Magnitudes x-1 .. x+4 of row y; zero outside the image.
void loadRow(int y, int x, out int m[6]) {
  for (int k = 0; k < 6; ++k) m[k] = 0;
  if (y < 0 || y >= pc.height) return;
  uint base = uint(y * (pc.stride / 2));
  int first = max(x - 2, 0) / 2, last = min(x + 4, pc.width - 1) / 2;
  for (int w = first; w <= last; ++w) {
    uint word = magnitude[base + uint(w)];
    for (int h = 0; h < 2; ++h) {
      int px = 2 * w + h, k = px - (x - 1);
      if (k >= 0 && k < 6 && px < pc.width) m[k] = int((word >> (16 * h)) & 0xFFFFu);
    }
  }
}

const int CANNY_SHIFT = 15;
const int TG22 = 13573;  // round(tan(22.5°) * 2^15)

void main() {
  int x = pc.rect.x + int(gl_GlobalInvocationID.x) * 4;
  int y = pc.rect.y + int(gl_GlobalInvocationID.y);
  if (x >= pc.rect.z || y >= pc.rect.w) return;
  uint out_index = uint(y * pc.stride + x) >> 2;
  int centre[6];
  loadRow(y, x, centre);
  if (max(max(centre[1], centre[2]), max(centre[3], centre[4])) <= pc.low) {
    classes[out_index] = 0u;  // nothing above the low threshold: the common case
    return;
  }
  int above[6], below[6];
  loadRow(y - 1, x, above);
  loadRow(y + 1, x, below);
  uvec4 result = uvec4(0u);
  for (int i = 0; i < 4; ++i) {
    int m = centre[i + 1];
    if (m <= pc.low || x + i >= pc.width) continue;
    uint g = gradient[uint(y * pc.stride + x + i)];
    int xs = int(g << 16) >> 16, ys = int(g) >> 16;
    int ax = abs(xs), ay = abs(ys) << CANNY_SHIFT;
    int tg22x = ax * TG22;
    bool is_max;
    if (ay < tg22x) {
      is_max = m > centre[i] && m >= centre[i + 2];
    } else {
      int tg67x = tg22x + (ax << (CANNY_SHIFT + 1));
      if (ay > tg67x) {
        is_max = m > above[i + 1] && m >= below[i + 1];
      } else {
        int s = (xs ^ ys) < 0 ? -1 : 1;
        is_max = m > above[i + 1 - s] && m > below[i + 1 + s];
      }
    }
    if (is_max) result[i] = m > pc.high ? 2u : 1u;
  }
  classes[out_index] = packBytes(result);
}

#version 460
// Canny non-maximum suppression and double threshold, following cv::Canny's rules:
// the gradient direction picks the neighbour pair (with OpenCV's tan(22.5°) sectors
// and its asymmetric > / >= tests), magnitudes outside the image count as zero.
// Results go to two bit planes, 32 pixels per word: `strong` (above high) and `weak`
// (above low only), which the hysteresis sweeps work on 32 pixels at a time.
#extension GL_GOOGLE_include_directive : require
#include "packed_u8.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(std430, binding = 0) readonly buffer Magnitude { uint magnitude[]; };  // two 16-bit values per word
layout(std430, binding = 1) readonly buffer Gradient { uint gradient[]; };
layout(std430, binding = 2) writeonly buffer Planes { uint planes[]; };  // strong plane, then weak plane

layout(push_constant) uniform Params {
  ivec4 rect;  // pixels; x0 and x1 multiples of 32
  int width;
  int height;
  int stride;  // pixels per row of the magnitude and gradient images
  int plane_words;  // words per row of a bit plane
  int low;
  int high;
} pc;

const int CANNY_SHIFT = 15;
const int TG22 = 13573;  // round(tan(22.5°) * 2^15), as cv::Canny

// Word j of row y: the magnitudes of pixels x-2+2j and x-1+2j; zero outside the image.
uint pairAt(int y, int x, int j) {
  int px = x - 2 + 2 * j;
  if (y < 0 || y >= pc.height || px < 0 || px >= pc.width) return 0u;
  uint w = magnitude[uint(y * (pc.stride / 2) + px / 2)];
  return px + 1 < pc.width ? w : (w & 0xFFFFu);
}

int lo(uint w) { return int(w & 0xFFFFu); }
int hi(uint w) { return int(w >> 16); }

// One pixel: magnitude m, its row neighbours l/r and the three above and below.
bool isMaximum(int m, int l, int r, int ul, int u, int ur, int dl, int d, int dr, uint g) {
  int xs = int(g << 16) >> 16, ys = int(g) >> 16;
  int ax = abs(xs), ay = abs(ys) << CANNY_SHIFT;
  int tg22x = ax * TG22;
  if (ay < tg22x) return m > l && m >= r;
  int tg67x = tg22x + (ax << (CANNY_SHIFT + 1));
  if (ay > tg67x) return m > u && m >= d;
  bool same_sign = (xs ^ ys) >= 0;  // s = 1 in cv::Canny: up-left against down-right
  return same_sign ? (m > ul && m > dr) : (m > ur && m > dl);
}

void main() {
  int x = pc.rect.x + int(gl_GlobalInvocationID.x) * 32;
  int y = pc.rect.y + int(gl_GlobalInvocationID.y);
  if (x >= pc.rect.z || y >= pc.rect.w) return;
  uint out_index = uint(y * pc.plane_words + x / 32);
  uint plane = uint(pc.plane_words * pc.height);
  bool any_candidate = false;
  for (int j = 1; j <= 16; ++j) {
    uint w = pairAt(y, x, j);
    any_candidate = any_candidate || lo(w) > pc.low || hi(w) > pc.low;
  }
  if (!any_candidate) {  // nothing above the low threshold: the common case
    planes[out_index] = 0u;
    planes[plane + out_index] = 0u;
    return;
  }
  // Slide a window of three words per row along the 32 pixels, two pixels a step.
  uint a0 = pairAt(y - 1, x, 0), a1 = pairAt(y - 1, x, 1);
  uint c0 = pairAt(y, x, 0), c1 = pairAt(y, x, 1);
  uint b0 = pairAt(y + 1, x, 0), b1 = pairAt(y + 1, x, 1);
  uint strong = 0u, weak = 0u;
  uint grad_row = uint(y * pc.stride + x);
  for (int j = 1; j <= 16; ++j) {
    uint a2 = pairAt(y - 1, x, j + 1), c2 = pairAt(y, x, j + 1), b2 = pairAt(y + 1, x, j + 1);
    int i = 2 * j - 2;  // bit of the low pixel of word j
    int m = lo(c1);
    if (m > pc.low && isMaximum(m, hi(c0), hi(c1), hi(a0), lo(a1), hi(a1), hi(b0), lo(b1), hi(b1),
                                gradient[grad_row + uint(i)])) {
      if (m > pc.high) strong |= 1u << i;
      else weak |= 1u << i;
    }
    m = hi(c1);
    if (m > pc.low && isMaximum(m, lo(c1), lo(c2), lo(a1), hi(a1), lo(a2), lo(b1), hi(b1), lo(b2),
                                gradient[grad_row + uint(i + 1)])) {
      if (m > pc.high) strong |= 2u << i;
      else weak |= 2u << i;
    }
    a0 = a1; a1 = a2;
    c0 = c1; c1 = c2;
    b0 = b1; b1 = b2;
  }
  planes[out_index] = strong;
  planes[plane + out_index] = weak;
}

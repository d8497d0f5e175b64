#version 460
// Canny hysteresis as directional sweeps over the class map (0 none, 1 weak, 2 strong;
// four pixels per word), in place. A weak pixel becomes strong when one of its eight
// neighbours is strong. Each invocation walks one column of words (down or up) or one
// row (right or left) sequentially, so a chain is followed arbitrarily far in one
// sweep along its direction; a round of four sweeps handles nearly every chain and
// further rounds run only while something changed (see canny_hysteresis_gate). Words
// outside the rectangle read as zero, so connectivity stays inside it.
#extension GL_GOOGLE_include_directive : require
#include "packed_u8.glsl"

layout(local_size_x = 64) in;

layout(constant_id = 0) const int DIRECTION = 0;  // 0 down, 1 up, 2 right, 3 left

layout(std430, binding = 0) coherent buffer Classes { uint classes[]; };
layout(std430, binding = 1) buffer State { uint state[]; };  // state[round] = something changed

layout(push_constant) uniform Params {
  ivec4 rect;  // in words: wx0, y0, wx1, y1
  int row_words;
  int round_index;
} pc;

const uint LOW_BITS = 0x01010101u;

uint wordAt(int wx, int y) {
  if (wx < pc.rect.x || wx >= pc.rect.z || y < pc.rect.y || y >= pc.rect.w) return 0u;
  return classes[uint(y * pc.row_words + wx)];
}

uint strongBits(uint w) { return (w >> 1) & LOW_BITS; }

// Strong bits spread to the horizontally adjacent pixels, across word boundaries.
uint spread(uint left, uint mid, uint right) {
  uint l = strongBits(left), m = strongBits(mid), r = strongBits(right);
  return m | (m << 8) | (m >> 8) | (l >> 24) | (r << 24);
}

void visit(int wx, int y) {
  uint word = classes[uint(y * pc.row_words + wx)];
  uint weak = word & LOW_BITS & ~strongBits(word);
  if (weak == 0u) return;
  uint strong = strongBits(word);
  uint reach = spread(wordAt(wx - 1, y - 1), wordAt(wx, y - 1), wordAt(wx + 1, y - 1)) |
               spread(wordAt(wx - 1, y), word, wordAt(wx + 1, y)) |
               spread(wordAt(wx - 1, y + 1), wordAt(wx, y + 1), wordAt(wx + 1, y + 1));
  uint grown = strong | (weak & reach);
  for (int i = 0; i < 3; ++i) grown |= weak & ((grown << 8) | (grown >> 8));
  if (grown == strong) return;
  classes[uint(y * pc.row_words + wx)] = (grown << 1) | (weak & ~grown);
  state[pc.round_index] = 1u;
}

void main() {
  int lane = int(gl_GlobalInvocationID.x);
  if (DIRECTION <= 1) {
    int wx = pc.rect.x + lane;
    if (wx >= pc.rect.z) return;
    for (int i = pc.rect.y; i < pc.rect.w; ++i) visit(wx, DIRECTION == 0 ? i : pc.rect.w - 1 - (i - pc.rect.y));
  } else {
    int y = pc.rect.y + lane;
    if (y >= pc.rect.w) return;
    for (int i = pc.rect.x; i < pc.rect.z; ++i) visit(DIRECTION == 2 ? i : pc.rect.z - 1 - (i - pc.rect.x), y);
  }
}

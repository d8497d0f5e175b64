#version 460
// Canny hysteresis as directional sweeps over the strong/weak bit planes (32 pixels
// per word), in place: a weak pixel becomes strong when one of its eight neighbours
// is strong. Each invocation walks one column of words (down or up) or one row
// (right or left) sequentially, so a chain is followed arbitrarily far in one sweep
// along its direction, and within a word a fill spreads along runs of weak pixels.
// Rounds of four sweeps repeat only while something changed (canny_hysteresis_gate).
// Words outside the rectangle read as zero, so connectivity stays inside it.
layout(local_size_x = 8) in;

layout(constant_id = 0) const int DIRECTION = 0;  // 0 down, 1 up, 2 right, 3 left

layout(std430, binding = 0) coherent buffer Planes { uint planes[]; };  // strong, then weak
layout(std430, binding = 1) buffer State { uint state[]; };  // state[round] = something changed

layout(push_constant) uniform Params {
  ivec4 rect;  // in words: wx0, y0, wx1, y1
  int plane_words;
  int round_index;
  int height;
} pc;

uint strongAt(int wx, int y) {
  if (wx < pc.rect.x || wx >= pc.rect.z || y < pc.rect.y || y >= pc.rect.w) return 0u;
  return planes[uint(y * pc.plane_words + wx)];
}

// Strong bits spread to the horizontally adjacent pixels, across word boundaries.
uint spread(uint left, uint mid, uint right) { return mid | (mid << 1) | (mid >> 1) | (left >> 31) | (right << 31); }

void visit(int wx, int y) {
  uint index = uint(y * pc.plane_words + wx);
  uint weak = planes[uint(pc.plane_words * pc.height) + index];
  if (weak == 0u) return;
  uint strong = planes[index];
  weak &= ~strong;
  if (weak == 0u) return;
  uint reach = spread(strongAt(wx - 1, y - 1), strongAt(wx, y - 1), strongAt(wx + 1, y - 1)) |
               spread(strongAt(wx - 1, y), strong, strongAt(wx + 1, y)) |
               spread(strongAt(wx - 1, y + 1), strongAt(wx, y + 1), strongAt(wx + 1, y + 1));
  uint grown = strong | (weak & reach);
  if (grown == strong) return;
  for (uint previous = 0u; previous != grown;) {  // fill along runs of weak pixels
    previous = grown;
    grown |= weak & ((grown << 1) | (grown >> 1));
  }
  planes[index] = grown;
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

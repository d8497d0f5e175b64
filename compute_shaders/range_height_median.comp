#version 460
// Range sensor -> height map, second half: the median of each hit cell's hit
// neighbours within RADIUS (a time-of-flight edge leaves single-cell spikes). Cells
// nothing fell in stay NaN; the filter fills no holes. The middle of the sorted window
// is the upper median, as the CPU reference's nth_element(size / 2) picks.

layout(local_size_x = 8, local_size_y = 8) in;
layout(constant_id = 0) const int RADIUS = 1;
const int WINDOW = (2 * RADIUS + 1) * (2 * RADIUS + 1);

layout(std430, binding = 0) readonly buffer Cells { uint cells[]; };
layout(std430, binding = 1) writeonly buffer Heights { float heights[]; };

layout(push_constant) uniform Params {
  int rows, cols;
} pc;

float fromOrderedBits(uint k) {
  return uintBitsToFloat((k & 0x80000000u) != 0u ? k & 0x7FFFFFFFu : ~k);
}

void main() {
  ivec2 at = ivec2(gl_GlobalInvocationID.xy);  // (col, row)
  if (at.x >= pc.cols || at.y >= pc.rows) return;
  int index = at.y * pc.cols + at.x;
  if (cells[index] == 0u) {
    heights[index] = uintBitsToFloat(0x7FC00000u);  // NaN
    return;
  }
  float window[WINDOW];
  int n = 0;
  for (int dr = -RADIUS; dr <= RADIUS; ++dr)
    for (int dc = -RADIUS; dc <= RADIUS; ++dc) {
      ivec2 p = at + ivec2(dc, dr);
      if (p.x < 0 || p.y < 0 || p.x >= pc.cols || p.y >= pc.rows) continue;
      uint k = cells[p.y * pc.cols + p.x];
      if (k == 0u) continue;
      // Insertion sort as the window fills.
      float value = fromOrderedBits(k);
      int i = n++;
      while (i > 0 && window[i - 1] > value) {
        window[i] = window[i - 1];
        --i;
      }
      window[i] = value;
    }
  heights[index] = window[n / 2];
}

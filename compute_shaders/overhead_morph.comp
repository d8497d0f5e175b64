#version 460
// Overhead camera, step 2: erosion or dilation of every class mask at once, with a
// (2 RADIUS + 1) square: the AND (erode) or OR (dilate) of the window's mask bytes.
// Pixels outside the image are left out of the window, as cv::erode and cv::dilate
// treat their default constant border. Byte-parallel: one invocation makes a word of
// four pixels, combining whole words shifted by whole bytes (a row's window) over the
// window's rows, instead of one byte at a time.

layout(local_size_x = 64) in;
layout(constant_id = 0) const int RADIUS = 1;  // at most 4: the window spans a word each side
layout(constant_id = 1) const bool DILATE = false;

layout(std430, binding = 0) readonly buffer Source { uint source[]; };
layout(std430, binding = 1) writeonly buffer Target { uint target[]; };

layout(push_constant) uniform Params {
  int width, height;  // width a multiple of 4
} pc;

// What a pixel outside the image contributes: nothing to the AND or the OR.
const uint BORDER = DILATE ? 0u : 0xFFFFFFFFu;

uint combine(uint a, uint b) { return DILATE ? a | b : a & b; }

// The row-window combination for the four pixels of word `x` in row `y`.
uint rowWindow(int y, int x, int words_per_row) {
  int base = y * words_per_row;
  uint left = x > 0 ? source[base + x - 1] : BORDER;
  uint centre = source[base + x];
  uint right = x + 1 < words_per_row ? source[base + x + 1] : BORDER;
  uint acc = centre;
  for (int k = 1; k <= RADIUS; ++k) {
    // Pixel i's neighbour i - k: bytes shifted up by k, the low ones from the left word.
    uint from_left = k < 4 ? (centre << (8 * k)) | (left >> (32 - 8 * k)) : left;
    uint from_right = k < 4 ? (centre >> (8 * k)) | (right << (32 - 8 * k)) : right;
    acc = combine(acc, combine(from_left, from_right));
  }
  return acc;
}

void main() {
  int w = int(gl_GlobalInvocationID.x);
  int words_per_row = pc.width / 4;
  if (w >= words_per_row * pc.height) return;
  int y = w / words_per_row, x = w % words_per_row;
  uint acc = BORDER;
  for (int dy = -RADIUS; dy <= RADIUS; ++dy) {
    int yy = y + dy;
    if (yy >= 0 && yy < pc.height) acc = combine(acc, rowWindow(yy, x, words_per_row));
  }
  target[w] = acc;
}

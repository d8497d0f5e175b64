#version 460
// Canny hysteresis as directional sweeps over the strong/weak bit planes (32 pixels
// per word), in place: a weak pixel becomes strong when one of its eight neighbours
// is strong. Each invocation walks a column of four-word chunks (down or up) or one
// row (right or left) sequentially, so a chain is followed arbitrarily far in one sweep
// along its direction, and within a word a carry trick fills whole runs of weak
// pixels at once.
// Rounds of four sweeps repeat only while something changed: a sweep that changes a
// word writes the indirect dispatch size of the next round, which is zero otherwise,
// so a converged frame skips the remaining rounds without a readback.
// Words outside the rectangle read as zero, so connectivity stays inside it.
layout(local_size_x = 8) in;

// One dispatch runs all four sweeps of a round at the same time: columns down and up,
// then rows right and left, each an invocation. Their races are benign: bits only
// ever grow towards the hysteresis result, a word one of them overwrites is grown
// again later, and rounds continue until one changes nothing, which only the exact
// result allows (every invocation then read a state its sweep leaves unchanged).

layout(binding = 0, r32ui) coherent uniform uimageBuffer planes;  // strong, then weak
layout(std430, binding = 1) writeonly buffer Rounds { uint rounds[]; };  // per round: its dispatch size
layout(binding = 2, rgba32ui) coherent uniform uimageBuffer planes16;  // the planes, four words per texel

layout(push_constant) uniform Params {
  ivec4 rect;  // in words: wx0, y0, wx1, y1
  int plane_words;
  int round_index;
  int height;
  int round_count;
  uint round_groups;  // dispatch size of a full round
} pc;

void requestNextRound() {
  if (pc.round_index + 1 >= pc.round_count) return;
  uint base = uint(3 * (pc.round_index + 1));
  rounds[base] = pc.round_groups;
  rounds[base + 1u] = 1u;
  rounds[base + 2u] = 1u;
}

uint strongAt(int wx, int y) {
  if (wx < pc.rect.x || wx >= pc.rect.z || y < pc.rect.y || y >= pc.rect.w) return 0u;
  return imageLoad(planes, y * pc.plane_words + wx).x;
}

// Strong bits spread to the horizontally adjacent pixels, across word boundaries.
uint spread(uint left, uint mid, uint right) { return mid | (mid << 1) | (mid >> 1) | (left >> 31) | (right << 31); }

// Every bit of `allowed` in a run of set bits that holds a bit of `seeds` (seeds are
// a subset of allowed): adding the seeds makes a carry ripple up through each seeded
// run, which the xor exposes; bit reversal does the same downwards. No loop, so no
// divergent iteration counts.
uint fillUp(uint allowed, uint seeds) { return allowed & (((allowed + seeds) ^ allowed) | seeds); }
uint fillRuns(uint allowed, uint seeds) {
  uint down = bitfieldReverse(fillUp(bitfieldReverse(allowed), bitfieldReverse(seeds)));
  return fillUp(allowed, seeds) | down;
}

// One word of the sweep: its strong and weak bits, and the strong words around it
// (left, centre, right of the rows above and below; left and right in its own row).
uint grow(uint s, uint w, uint al, uint a, uint ar, uint sl, uint sr, uint bl, uint b, uint br) {
  uint reach = spread(al, a, ar) | spread(sl, s, sr) | spread(bl, b, br);
  return fillRuns(w | s, s | (w & ~s & reach));
}

// Four words (chunk c) of row y from plane `offset`, zero outside the rectangle.
uvec4 chunkAt(int c, int y, uint offset) {
  if (y < pc.rect.y || y >= pc.rect.w || 4 * c + 3 < pc.rect.x || 4 * c >= pc.rect.z) return uvec4(0u);
  uvec4 v = imageLoad(planes16, int(offset + uint(y * pc.plane_words + 4 * c)) >> 2);
  for (int k = 0; k < 4; ++k)
    if (4 * c + k < pc.rect.x || 4 * c + k >= pc.rect.z) v[k] = 0u;
  return v;
}

// Horizontal sweep of row y, four words per step with the neighbours in registers.
void sweepRow(int y, bool rightwards) {
  uint weak_plane = uint(pc.plane_words * pc.height);
  int first = pc.rect.x >> 2, last = (pc.rect.z - 1) >> 2;
  int step = rightwards ? 1 : -1;
  int c = rightwards ? first : last;
  uvec4 s = chunkAt(c, y, 0u), w = chunkAt(c, y, weak_plane), a = chunkAt(c, y - 1, 0u), b = chunkAt(c, y + 1, 0u);
  uint behind_s = 0u, behind_a = 0u, behind_b = 0u;  // the word just before the chunk, in sweep order
  bool changed = false;
  for (int n = 0; n <= last - first; ++n, c += step) {
    uvec4 s2 = chunkAt(c + step, y, 0u), w2 = chunkAt(c + step, y, weak_plane);
    uvec4 a2 = chunkAt(c + step, y - 1, 0u), b2 = chunkAt(c + step, y + 1, 0u);
    uvec4 g;
    if (rightwards) {
      g.x = grow(s.x, w.x, behind_a, a.x, a.y, behind_s, s.y, behind_b, b.x, b.y);
      g.y = grow(s.y, w.y, a.x, a.y, a.z, g.x, s.z, b.x, b.y, b.z);
      g.z = grow(s.z, w.z, a.y, a.z, a.w, g.y, s.w, b.y, b.z, b.w);
      g.w = grow(s.w, w.w, a.z, a.w, a2.x, g.z, s2.x, b.z, b.w, b2.x);
      behind_s = g.w, behind_a = a.w, behind_b = b.w;
    } else {
      g.w = grow(s.w, w.w, a.z, a.w, behind_a, s.z, behind_s, b.z, b.w, behind_b);
      g.z = grow(s.z, w.z, a.y, a.z, a.w, s.y, g.w, b.y, b.z, b.w);
      g.y = grow(s.y, w.y, a.x, a.y, a.z, s.x, g.z, b.x, b.y, b.z);
      g.x = grow(s.x, w.x, a2.w, a.x, a.y, s2.w, g.y, b2.w, b.x, b.y);
      behind_s = g.x, behind_a = a.x, behind_b = b.x;
    }
    if (g != s) {
      imageStore(planes16, (y * pc.plane_words + 4 * c) >> 2, g);
      changed = true;
    }
    s = s2, w = w2, a = a2, b = b2;
  }
  if (changed) requestNextRound();
}

// Vertical sweep of the four-word column chunk c: the row just grown stays in
// registers as the next row's "above" (or "below" going up).
void sweepColumn(int c, bool downwards) {
  uint weak_plane = uint(pc.plane_words * pc.height);
  int step = downwards ? 1 : -1;
  int y = downwards ? pc.rect.y : pc.rect.w - 1;
  int left = 4 * c - 1, right = 4 * c + 4;
  // Rows enter as "ahead", then become the current row, then "behind": each strong
  // word is fetched once per sweep (a value another sweep grew meanwhile is picked
  // up in a later round, as with any benign race here).
  uvec4 behind = chunkAt(c, y - step, 0u), s = chunkAt(c, y, 0u);
  uint bl = strongAt(left, y - step), br = strongAt(right, y - step);
  uint sl = strongAt(left, y), sr = strongAt(right, y);
  bool changed = false;
  for (int n = 0; n < pc.rect.w - pc.rect.y; ++n, y += step) {
    uvec4 w = chunkAt(c, y, weak_plane), ahead = chunkAt(c, y + step, 0u);
    uint al = strongAt(left, y + step), ar = strongAt(right, y + step);
    uvec4 g;  // left to right, then right to left within the chunk
    g.x = grow(s.x, w.x, bl, behind.x, behind.y, sl, s.y, al, ahead.x, ahead.y);
    g.y = grow(s.y, w.y, behind.x, behind.y, behind.z, g.x, s.z, ahead.x, ahead.y, ahead.z);
    g.z = grow(s.z, w.z, behind.y, behind.z, behind.w, g.y, s.w, ahead.y, ahead.z, ahead.w);
    g.w = grow(s.w, w.w, behind.z, behind.w, br, g.z, sr, ahead.z, ahead.w, ar);
    g.z = grow(g.z, w.z, behind.y, behind.z, behind.w, g.y, g.w, ahead.y, ahead.z, ahead.w);
    g.y = grow(g.y, w.y, behind.x, behind.y, behind.z, g.x, g.z, ahead.x, ahead.y, ahead.z);
    g.x = grow(g.x, w.x, bl, behind.x, behind.y, sl, g.y, al, ahead.x, ahead.y);
    if (g != s) {
      imageStore(planes16, (y * pc.plane_words + 4 * c) >> 2, g);
      changed = true;
    }
    behind = g, s = ahead;
    bl = sl, br = sr, sl = al, sr = ar;
  }
  if (changed) requestNextRound();
}

void main() {
  int lane = int(gl_GlobalInvocationID.x);
  int columns = ((pc.rect.z + 3) >> 2) - (pc.rect.x >> 2), rows = pc.rect.w - pc.rect.y;
  if (lane < 2 * columns) {
    sweepColumn((pc.rect.x >> 2) + lane % columns, lane < columns);
  } else if (lane < 2 * columns + 2 * rows) {
    lane -= 2 * columns;
    sweepRow(pc.rect.y + lane % rows, lane < rows);
  }
}

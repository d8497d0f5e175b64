// Helpers for 8-bit images stored four pixels per 32-bit word (little-endian bytes)
// and sixteen per uvec4, the layout of every front-end pass: wide loads and stores
// matter on CPU implementations such as lavapipe.
#ifndef PACKED_U8_GLSL
#define PACKED_U8_GLSL

uint byteOf(uint word, uint i) { return (word >> (8u * i)) & 0xFFu; }

uvec4 unpackBytes(uint word) {
  return uvec4(word & 0xFFu, (word >> 8) & 0xFFu, (word >> 16) & 0xFFu, word >> 24);
}

uint packBytes(uvec4 b) {
  b = min(b, uvec4(255u));
  return b.x | (b.y << 8) | (b.z << 16) | (b.w << 24);
}

// OpenCV's BORDER_REFLECT_101: ... 2 1 | 0 1 2 ... n-1 | n-2 ...
int reflect101(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * n - 2 - i;
  return i;
}

// Sixteen 8-bit pixels in a uvec4, the unit the front-end passes load and store.
uint byte16(uvec4 v, int i) { return (v[i >> 2] >> (8 * (i & 3))) & 0xFFu; }
// Eight 16-bit values in a uvec4.
uint half8(uvec4 v, int i) { return (v[i >> 1] >> (16 * (i & 1))) & 0xFFFFu; }

// The identity, in a form the JIT of CPU implementations cannot see through. Lavapipe
// stores a vector lane by lane, and LLVM then moves the arithmetic that produced the
// stored value into that scalar loop (it scalarises extracts of cheap vector
// operations). A min() against a value known only at run time (every front-end
// dispatch has one workgroup in z) stops that, so the arithmetic stays vectorised.
uvec4 vectorised(uvec4 v) { return min(v, uvec4(0xFFFFFFFFu >> (gl_NumWorkGroups.z - 1u))); }
uint vectorised(uint v) { return min(v, 0xFFFFFFFFu >> (gl_NumWorkGroups.z - 1u)); }
#endif

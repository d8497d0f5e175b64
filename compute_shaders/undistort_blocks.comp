#version 460
// The per-pixel path of the undistortion, for the 16-pixel blocks listed at camera
// set-up whose samples do not fit undistort.comp's band (strong distortion).
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 64) in;

layout(push_constant) uniform Params {
  ivec4 rect;
  int width;
  int height;
  int stride;
  int frac_bits;
  int block_count;
} pc;

#include "undistort_common.glsl"

layout(std430, binding = 3) readonly buffer Blocks { uint blocks[]; };  // (y << 16) | first pixel x / 16

// Two horizontally adjacent source pixels (x, x+1) of row y; zero outside the image.
uvec2 pair(int x, int y) {
  if (y < 0 || y >= pc.height) return uvec2(0u);
  if (x >= 0 && x + 1 < pc.width) {
    uint offset = uint(y * pc.stride + x);
    uint shift = (offset & 3u) * 8u;
    uint word = src[offset >> 2] >> shift;
    uint second = shift == 24u ? src[(offset >> 2) + 1u] : (word >> 8);
    return uvec2(word & 0xFFu, second & 0xFFu);
  }
  uint o0 = uint(y * pc.stride + x), o1 = o0 + 1u;
  uint a = (x >= 0 && x < pc.width) ? byteOf(src[o0 >> 2], o0 & 3u) : 0u;
  uint b = (x + 1 >= 0 && x + 1 < pc.width) ? byteOf(src[o1 >> 2], o1 & 3u) : 0u;
  return uvec2(a, b);
}

// Fixed-point source position of a table entry: integer pixel and fraction (in 1/32).
void decode(uint entry, out int x0, out int y0, out uvec2 frac) {
  uint fx = entry & 0xFFFFu, fy = entry >> 16;
  x0 = int(fx >> pc.frac_bits) - 1;  // one pixel offset keeps the table unsigned
  y0 = int(fy >> pc.frac_bits) - 1;
  uint mask = (1u << pc.frac_bits) - 1u;
  frac = uvec2(fx & mask, fy & mask) << uint(5 - pc.frac_bits);
}

uint sampleAt(uint entry) {
  if (entry == 0xFFFFFFFFu) return 0u;
  int x0, y0;
  uvec2 frac;
  decode(entry, x0, y0, frac);
  return bilinear(pair(x0, y0), pair(x0, y0 + 1), frac);
}

uint direct(uvec4 e) { return packBytes(uvec4(sampleAt(e.x), sampleAt(e.y), sampleAt(e.z), sampleAt(e.w))); }

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= uint(pc.block_count)) return;
  int y = int(blocks[i] >> 16), x = int(blocks[i] & 0xFFFFu) * 16;
  if (x < pc.rect.x || x >= pc.rect.z || y < pc.rect.y || y >= pc.rect.w) return;
  uint base = uint(y * pc.stride + x) >> 2;
  dst[base >> 2] = uvec4(direct(map_table[base]), direct(map_table[base + 1u]), direct(map_table[base + 2u]),
                         direct(map_table[base + 3u]));
}

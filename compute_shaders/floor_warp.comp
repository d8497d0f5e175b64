#version 460
// Ground-plane reconstruction (thesis 5.1): each cell of a top-down floor mosaic looks
// up the camera pixel that sees it through the floor homography and samples the gray
// frame bilinearly (as cv::warpPerspective with INTER_LINEAR, inverse map). Cells the
// view covers are overwritten, so newer views replace older ones; the rest keep what
// they had. A coverage byte per cell (255 seen) comes along.
#extension GL_GOOGLE_include_directive : require
#include "packed_u8.glsl"

layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Frame { uint frame[]; };  // gray, rows of `stride` bytes
layout(std430, binding = 1) buffer Mosaic { uint mosaic[]; };         // gray, four cells per word
layout(std430, binding = 2) buffer Seen { uint seen[]; };             // 255 where a view has covered the cell

layout(push_constant) uniform Params {
  mat3x4 cell_to_pixel;  // rows of the 3x3 map from mosaic (col, row, 1) to camera pixels, padded
  int width, height, stride;  // camera frame
  int cols, rows;             // mosaic, cols a multiple of 4
} pc;

uint pixelAt(int x, int y) {
  int offset = y * pc.stride + x;
  return byteOf(frame[offset >> 2], uint(offset & 3));
}

void main() {
  int w = int(gl_GlobalInvocationID.x);
  int words_per_row = pc.cols / 4;
  if (w >= words_per_row * pc.rows) return;
  int row = w / words_per_row, col0 = (w % words_per_row) * 4;
  uint out_word = mosaic[w], seen_word = seen[w];
  for (int i = 0; i < 4; ++i) {
    vec3 cell = vec3(float(col0 + i), float(row), 1.0);
    vec3 p = vec3(dot(pc.cell_to_pixel[0].xyz, cell), dot(pc.cell_to_pixel[1].xyz, cell), dot(pc.cell_to_pixel[2].xyz, cell));
    if (p.z <= 0.0) continue;  // behind the camera
    vec2 uv = p.xy / p.z;
    // Both neighbours of the bilinear sample must lie in the frame.
    if (uv.x < 0.0 || uv.y < 0.0 || uv.x > float(pc.width - 1) || uv.y > float(pc.height - 1)) continue;
    ivec2 base = min(ivec2(floor(uv)), ivec2(pc.width - 2, pc.height - 2));
    vec2 f = uv - vec2(base);
    float top = mix(float(pixelAt(base.x, base.y)), float(pixelAt(base.x + 1, base.y)), f.x);
    float bottom = mix(float(pixelAt(base.x, base.y + 1)), float(pixelAt(base.x + 1, base.y + 1)), f.x);
    uint value = uint(clamp(round(mix(top, bottom, f.y)), 0.0, 255.0));
    uint shift = 8u * uint(i);
    out_word = (out_word & ~(0xFFu << shift)) | (value << shift);
    seen_word |= 0xFFu << shift;
  }
  mosaic[w] = out_word;
  seen[w] = seen_word;
}

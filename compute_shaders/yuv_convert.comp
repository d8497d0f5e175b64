#version 460
#extension GL_EXT_samplerless_texture_functions : require  // texel buffers without a sampler
// Camera frame -> 8-bit gray (and optionally RGBA8), sixteen pixels per invocation.
// Gray from YUV is the luma plane, as cv::cvtColor(COLOR_YUV2GRAY_*) defines it; RGB
// uses OpenCV's fixed-point BT.601 video-range coefficients, so results match
// cv::cvtColor. The format is a specialization constant so each compiles to
// straight-line code.
#extension GL_GOOGLE_include_directive : require
#include "packed_u8.glsl"
#include "block_grid.glsl"


layout(constant_id = 0) const int FORMAT = 0;  // see engine/image/pixel_format.h
layout(constant_id = 1) const bool WRITE_RGBA = false;
layout(constant_id = 2) const bool ROWS_ALIGNED = false;  // width % 16 == 0: luma rows are uvec4-aligned

const int GRAY8 = 0, RGB8 = 1, BGR8 = 2, UYVY = 3, YUYV = 4, UYYVYY = 5, I420 = 6, NV12 = 7;

layout(binding = 0) uniform utextureBuffer src;  // R32: the frame, four bytes per texel
layout(std430, binding = 1) writeonly buffer Gray { uvec4 gray[]; };
layout(std430, binding = 2) writeonly buffer Rgba { uvec4 rgba[]; };  // four RGBA pixels per element
layout(binding = 3) uniform utextureBuffer src16;  // R32G32B32A32: the same frame, 16 bytes per texel

layout(push_constant) uniform Params {
  ivec4 rect;   // x0 (multiple of 16), y0, x1, y1: pixels to produce
  int width;
  int height;
  int stride;   // output row stride in bytes (multiple of 16)
} pc;

// Four bytes starting at any byte offset of the source.
uint load4(uint offset) {
  uint shift = (offset & 3u) * 8u;
  uint lo = texelFetch(src, int(offset >> 2)).x;
  if (shift == 0u) return lo;
  uint hi = texelFetch(src, int(offset >> 2) + 1).x;
  return (lo >> shift) | (hi << (32u - shift));
}

const int SHIFT = 20;
const int CY = 1220542, CUB = 2116026, CUG = -409993, CVG = -852492, CVR = 1673527;

uint yuvToRgba(int y, int u, int v) {
  int yy = max(0, y - 16) * CY;
  u -= 128;
  v -= 128;
  int round_half = 1 << (SHIFT - 1);
  int r = (yy + round_half + CVR * v) >> SHIFT;
  int g = (yy + round_half + CVG * v + CUG * u) >> SHIFT;
  int b = (yy + round_half + CUB * u) >> SHIFT;
  return packBytes(uvec4(clamp(ivec3(r, g, b), 0, 255), 255));
}

uint rgbToGray(uint r, uint g, uint b) {  // cv::COLOR_RGB2GRAY's 15-bit fixed point (OpenCV 4)
  return (r * 9798u + g * 19235u + b * 3735u + 16384u) >> 15;
}

bool lumaIsPlane() { return FORMAT == GRAY8 || FORMAT == I420 || FORMAT == NV12; }

// Four pixels starting at (x, y): their gray word, and RGBA when requested.
uint convert4(int x, int y, uint luma_word, out uvec4 colour) {
  uint w = uint(pc.width), h = uint(pc.height);
  uint px = uint(y) * w + uint(x);
  uvec4 luma = unpackBytes(luma_word);
  ivec4 u = ivec4(128), v = ivec4(128);
  uvec4 rgb_r = uvec4(0), rgb_g = uvec4(0), rgb_b = uvec4(0);
  bool is_rgb = FORMAT == RGB8 || FORMAT == BGR8;
  if (is_rgb) {
    uvec4 a = unpackBytes(load4(px * 3u)), b = unpackBytes(load4(px * 3u + 4u)), c = unpackBytes(load4(px * 3u + 8u));
    uvec4 c0 = uvec4(a.x, a.w, b.z, c.y), c1 = uvec4(a.y, b.x, b.w, c.z), c2 = uvec4(a.z, b.y, c.x, c.w);
    rgb_r = FORMAT == RGB8 ? c0 : c2;
    rgb_g = c1;
    rgb_b = FORMAT == RGB8 ? c2 : c0;
    luma = uvec4(rgbToGray(rgb_r.x, rgb_g.x, rgb_b.x), rgbToGray(rgb_r.y, rgb_g.y, rgb_b.y),
                 rgbToGray(rgb_r.z, rgb_g.z, rgb_b.z), rgbToGray(rgb_r.w, rgb_g.w, rgb_b.w));
  } else if (FORMAT == UYVY || FORMAT == YUYV) {
    uvec4 a = unpackBytes(load4(px * 2u)), b = unpackBytes(load4(px * 2u + 4u));
    if (FORMAT == UYVY) {
      luma = uvec4(a.y, a.w, b.y, b.w);
      u = ivec4(a.x, a.x, b.x, b.x);
      v = ivec4(a.z, a.z, b.z, b.z);
    } else {
      luma = uvec4(a.x, a.z, b.x, b.z);
      u = ivec4(a.y, a.y, b.y, b.y);
      v = ivec4(a.w, a.w, b.w, b.w);
    }
  } else if (FORMAT == UYYVYY) {  // IIDC 4:1:1: U Y0 Y1 V Y2 Y3 per four pixels
    uint off = px / 4u * 6u;
    uvec4 a = unpackBytes(load4(off));
    uint b = load4(off + 4u);
    luma = uvec4(a.y, a.z, byteOf(b, 0u), byteOf(b, 1u));
    u = ivec4(a.x);
    v = ivec4(a.w);
  } else if (WRITE_RGBA && (FORMAT == I420 || FORMAT == NV12)) {  // chroma at half resolution
    uint cy = uint(y) / 2u, cx = uint(x) / 2u;
    if (FORMAT == I420) {
      uint cw = w / 2u;
      uint u01 = load4(w * h + cy * cw + cx), v01 = load4(w * h + (w / 2u) * (h / 2u) + cy * cw + cx);
      u = ivec4(byteOf(u01, 0u), byteOf(u01, 0u), byteOf(u01, 1u), byteOf(u01, 1u));
      v = ivec4(byteOf(v01, 0u), byteOf(v01, 0u), byteOf(v01, 1u), byteOf(v01, 1u));
    } else {
      uvec4 uv = unpackBytes(load4(w * h + cy * w + cx * 2u));
      u = ivec4(uv.x, uv.x, uv.z, uv.z);
      v = ivec4(uv.y, uv.y, uv.w, uv.w);
    }
  }
  if (WRITE_RGBA) {
    for (int i = 0; i < 4; ++i)
      colour[i] = is_rgb ? packBytes(uvec4(rgb_r[i], rgb_g[i], rgb_b[i], 255u))
                         : (FORMAT == GRAY8 ? packBytes(uvec4(luma[i], luma[i], luma[i], 255u))
                                            : yuvToRgba(int(luma[i]), u[i], v[i]));
  }
  return packBytes(luma);
}

void main() {
  int x = pc.rect.x + blockIndex().x * 16;
  int y = pc.rect.y + blockIndex().y;
  if (x >= pc.rect.z || y >= pc.rect.w) return;
  uint px = uint(y * pc.width + x);
  uvec4 luma = uvec4(0u);
  if (lumaIsPlane()) {
    if (ROWS_ALIGNED) luma = texelFetch(src16, int(px >> 4));
    else luma = uvec4(load4(px), load4(px + 4u), load4(px + 8u), load4(px + 12u));
  }
  uvec4 out_gray;
  uint out_index = uint(y * pc.stride + x) >> 2;  // in 4-pixel units
  for (int q = 0; q < 4; ++q) {
    uvec4 colour;
    out_gray[q] = convert4(x + 4 * q, y, luma[q], colour);
    if (WRITE_RGBA) rgba[out_index + uint(q)] = vectorised(colour);
  }
  gray[out_index >> 2] = vectorised(out_gray);
}

#version 460
#extension GL_EXT_samplerless_texture_functions : require  // texel buffers without a sampler
// The SIFT pyramid's input: 8-bit gray to float (0..255), optionally doubled in size
// by bilinear interpolation with edge clamping, as cv::resize(INTER_LINEAR) does for
// cv::SIFT's upsampled first octave.
layout(local_size_x = 16, local_size_y = 4) in;

layout(binding = 0) uniform utextureBuffer src;  // R8, rows of src_width bytes
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };

layout(push_constant) uniform Params {
  int src_width, src_height;
  int width, height, stride;  // output
  int dst_offset;
  int upsample;
} pc;

float at(int x, int y) { return float(texelFetch(src, y * pc.src_width + x).r); }

void main() {
  const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
  if (x >= pc.width || y >= pc.height) return;
  float v;
  if (pc.upsample == 0) {
    v = at(x, y);
  } else {
    // Source coordinate (x + 0.5) / 2 - 0.5: weights 1/4 and 3/4, clamped at the edges.
    const float fx = (x + 0.5) * 0.5 - 0.5, fy = (y + 0.5) * 0.5 - 0.5;
    int x0 = int(floor(fx)), y0 = int(floor(fy));
    float ax = fx - x0, ay = fy - y0;
    if (x0 < 0) { x0 = 0; ax = 0; }
    if (x0 >= pc.src_width - 1) { x0 = pc.src_width - 1; ax = 0; }
    if (y0 < 0) { y0 = 0; ay = 0; }
    if (y0 >= pc.src_height - 1) { y0 = pc.src_height - 1; ay = 0; }
    const int x1 = min(x0 + 1, pc.src_width - 1), y1 = min(y0 + 1, pc.src_height - 1);
    const float top = at(x0, y0) * (1 - ax) + at(x1, y0) * ax;
    const float bottom = at(x0, y1) * (1 - ax) + at(x1, y1) * ax;
    v = top * (1 - ay) + bottom * ay;
  }
  dst[pc.dst_offset + y * pc.stride + x] = v;
}

#version 460
#extension GL_EXT_samplerless_texture_functions : require  // texel buffers without a sampler
// The next octave's first layer: every second pixel of the layer with twice the base
// sigma (cv::resize INTER_NEAREST to half size, as cv::SIFT).
layout(local_size_x = 16, local_size_y = 4) in;

layout(binding = 0) uniform textureBuffer src;  // the pyramid, R32F
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };

layout(push_constant) uniform Params {
  int src_offset, src_stride;
  int dst_offset, width, height, stride;
} pc;

void main() {
  const int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y);
  if (x >= pc.width || y >= pc.height) return;
  dst[pc.dst_offset + y * pc.stride + x] = texelFetch(src, pc.src_offset + 2 * y * pc.src_stride + 2 * x).r;
}

// How invocations map to the 16-pixel blocks of an image. Workgroups are 8 x 32
// invocations. By default the eight invocations of local x take neighbouring blocks
// of one row (adjacent memory, as GPUs prefer). CPU implementations such as lavapipe
// run consecutive local x as the lanes of one SIMD vector; with LANES_DOWN the eight
// lanes take the same block column in eight rows instead, so every test on x (the
// image borders) is uniform across a vector and no vector runs both sides of a
// border branch.
#ifndef BLOCK_GRID_GLSL
#define BLOCK_GRID_GLSL

layout(local_size_x = 8, local_size_y = 32) in;
layout(constant_id = 9) const bool LANES_DOWN = false;

// (block column, block row) of this invocation from the dispatch origin.
ivec2 blockIndex() {
  uvec2 g = gl_WorkGroupID.xy, l = gl_LocalInvocationID.xy;
  return ivec2(LANES_DOWN ? uvec2(g.x * 32u + l.y, g.y * 8u + l.x) : uvec2(g.x * 8u + l.x, g.y * 32u + l.y));
}
#endif

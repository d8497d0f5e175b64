#version 460
#extension GL_EXT_samplerless_texture_functions : require  // texel buffers without a sampler
// Visibility by rays (engine/visibility/visibility.h). Each candidate viewpoint has
// two grids of cells over the target's projection, one sample per cell: the inner grid
// covers the part inside the image, the outer grid the rest of the guard band. One
// workgroup takes an 8 x 8 tile of one grid. It first keeps the triangles whose
// projection can reach the tile (a tile binning, as a tiled rasteriser does), then each
// lane casts its cell's ray: to the target's kept triangles for its nearest surface and,
// in the inner grid, to the kept occluders, stopping at the first one nearer than the
// target. Per candidate it counts the inner cells that meet the target, those of them
// that nothing hides, and the outer cells outside the image that meet it. Triangles are
// in the candidate's camera frame, so a ray's parameter is its camera depth. Every lane
// tests the same triangle at once: on a CPU device the loop is as wide as the SIMD unit
// and its fetches are uniform.
layout(local_size_x = 64) in;

struct Candidate {
  vec4 intrinsics;  // fx, fy, cx, cy in framebuffer coordinates (pixel i spans [i, i + 1))
  vec4 inner;       // the inner grid's first cell corner u and v, its cells' width and height
  vec4 outer;       // the same for the outer grid
  ivec4 size;       // cells across and down of the inner grid, then of the outer grid
  ivec4 triangles;  // the target's first triangle and count, the occluders' first and count
  vec4 range;       // the near and far planes, the image's width and height
};

layout(std430, binding = 0) readonly buffer Candidates { Candidate candidates[]; };
layout(std430, binding = 1) readonly buffer Tiles { ivec4 tiles[]; };  // candidate, grid (0 inner, 1 outer), first cell x, y
layout(binding = 2) uniform textureBuffer corners;  // RGBA32F, three per triangle
layout(std430, binding = 3) buffer Counts { uint counts[]; };  // per candidate: inside, unoccluded, outside, 0

const int kListSize = 256;  // triangles kept per tile; beyond, the tile tests them all
shared int target_list[kListSize];
shared int occluder_list[kListSize];
shared uint list_sizes[2];
shared uint group_counts[3];

// Batches of more tiles than one dispatch may hold go in several dispatches.
layout(push_constant) uniform Push { int first_tile; } pc;

const float kNoHit = 1e30;

// A fixed pseudo-random offset in [0, 1) for a sample (a 32-bit integer hash): one
// sample at a random place in each grid cell. On a regular grid an edge parallel to
// the rows shifts the count by up to a row of samples; jittered, the errors along an
// edge mostly cancel.
float jitter(uint key) {
  key ^= key >> 16;
  key *= 0x7feb352du;
  key ^= key >> 15;
  key *= 0x846ca68bu;
  key ^= key >> 16;
  return float(key >> 8) * (1.0 / 16777216.0);
}

// Moller-Trumbore from the camera centre along dir (z = 1): the depth of the hit, or kNoHit.
float hitDepth(vec3 dir, int triangle) {
  vec3 a = texelFetch(corners, 3 * triangle).xyz;
  vec3 e1 = texelFetch(corners, 3 * triangle + 1).xyz - a, e2 = texelFetch(corners, 3 * triangle + 2).xyz - a;
  vec3 h = cross(dir, e2);
  float det = dot(e1, h);
  if (abs(det) < 1e-20) return kNoHit;
  float inv = 1.0 / det;
  vec3 from_a = -a;
  float u = dot(from_a, h) * inv;
  if (u < 0.0 || u > 1.0) return kNoHit;
  vec3 q = cross(from_a, e1);
  float v = dot(dir, q) * inv;
  if (v < 0.0 || u + v > 1.0) return kNoHit;
  return dot(e2, q) * inv;
}

vec3 rayThrough(vec2 p, vec4 intrinsics) { return vec3((p - intrinsics.zw) / intrinsics.xy, 1.0); }

// Whether triangle t's projection can reach the rectangle (u0, v0, u1, v1); always when
// a corner is not beyond the near plane (its projection is unbounded).
bool reaches(int t, vec4 rect, Candidate c) {
  vec2 lo = vec2(1e30), hi = vec2(-1e30);
  for (int k = 0; k < 3; ++k) {
    vec3 p = texelFetch(corners, 3 * t + k).xyz;
    if (p.z <= c.range.x) return true;
    vec2 q = c.intrinsics.xy * p.xy / p.z + c.intrinsics.zw;
    lo = min(lo, q);
    hi = max(hi, q);
  }
  return all(lessThan(lo, rect.zw)) && all(greaterThan(hi, rect.xy));
}

// Appends the triangles of [first, first + count) that reach the tile to a list.
void bin(int first, int count, vec4 rect, Candidate c, uint list) {
  for (int i = int(gl_LocalInvocationIndex); i < count; i += 64) {
    if (!reaches(first + i, rect, c)) continue;
    uint slot = atomicAdd(list_sizes[list], 1u);
    if (slot < uint(kListSize)) {
      if (list == 0u) target_list[slot] = first + i;
      else occluder_list[slot] = first + i;
    }
  }
}

float targetDepth(vec3 dir, Candidate c) {
  float nearest = kNoHit;
  bool all_of_them = list_sizes[0] > uint(kListSize);
  int n = all_of_them ? c.triangles.y : int(list_sizes[0]);
  for (int i = 0; i < n; ++i) {
    float depth = hitDepth(dir, all_of_them ? c.triangles.x + i : target_list[i]);
    if (depth > c.range.x && depth < c.range.y) nearest = min(nearest, depth);
  }
  return nearest;
}

bool hidden(vec3 dir, float target, Candidate c) {
  bool all_of_them = list_sizes[1] > uint(kListSize);
  int n = all_of_them ? c.triangles.w : int(list_sizes[1]);
  for (int i = 0; i < n; ++i) {
    float depth = hitDepth(dir, all_of_them ? c.triangles.z + i : occluder_list[i]);
    if (depth > c.range.x && depth < target) return true;
  }
  return false;
}

void main() {
  ivec4 tile = tiles[pc.first_tile + int(gl_WorkGroupID.x)];
  Candidate c = candidates[tile.x];
  bool inner = tile.y == 0;
  vec4 grid = inner ? c.inner : c.outer;
  ivec2 cells = inner ? c.size.xy : c.size.zw;
  if (gl_LocalInvocationIndex < 3) group_counts[gl_LocalInvocationIndex] = 0;
  if (gl_LocalInvocationIndex < 2) list_sizes[gl_LocalInvocationIndex] = 0;
  barrier();
  vec2 corner = grid.xy + vec2(tile.zw) * grid.zw;
  vec4 rect = vec4(corner, corner + 8.0 * grid.zw);
  bin(c.triangles.x, c.triangles.y, rect, c, 0u);
  if (inner) bin(c.triangles.z, c.triangles.w, rect, c, 1u);
  barrier();
  ivec2 cell = tile.zw + ivec2(int(gl_LocalInvocationIndex) % 8, int(gl_LocalInvocationIndex) / 8);
  if (all(lessThan(cell, cells))) {
    uint key = (uint(tile.x) * 2u + uint(tile.y)) * 2097152u + 2u * uint(cell.y * cells.x + cell.x);
    vec2 p = grid.xy + (vec2(cell) + vec2(jitter(key), jitter(key + 1u))) * grid.zw;
    bool in_image = p.x >= 0.0 && p.y >= 0.0 && p.x < c.range.z && p.y < c.range.w;
    if (inner || !in_image) {  // outer cells inside the image are the inner grid's
      vec3 dir = rayThrough(p, c.intrinsics);
      float target = targetDepth(dir, c);
      if (target < kNoHit) {
        if (!inner) {
          atomicAdd(group_counts[2], 1u);
        } else {
          atomicAdd(group_counts[0], 1u);
          if (!hidden(dir, target, c)) atomicAdd(group_counts[1], 1u);
        }
      }
    }
  }
  barrier();
  if (gl_LocalInvocationIndex < 3 && group_counts[gl_LocalInvocationIndex] > 0)
    atomicAdd(counts[4 * tile.x + int(gl_LocalInvocationIndex)], group_counts[gl_LocalInvocationIndex]);
}

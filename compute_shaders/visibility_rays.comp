#version 460
// Visibility by rays (engine/visibility/visibility.h). Each candidate viewpoint has two
// grids of cells over the target's projection, one sample per cell: the inner grid
// covers the part inside the image, the outer grid the rest of the guard band. The host
// cuts them into 8 x 8 tiles and lists per tile the triangles that reach it
// (tile_binning.h); here a workgroup of eight lanes takes one tile, a lane a row of
// eight cells. Each
// cell's ray goes to the target's listed triangles for its nearest surface and, in the
// inner grid, to the listed occluders, stopping at the first one nearer than the
// target. A lane writes one word: its row's cells that meet the target inside the
// image, those of them that nothing hides, and those outside the image that meet it.
//
// Triangles come projected (screen_triangles.h): a ray meets one where its sample lies
// inside three edge functions, at the inverse depth of an affine plane, so a test is a
// few multiply-adds. The lanes of a tile test the same triangle at once: their loads
// are uniform, which a CPU device turns into scalar loads, not gathers. No shared
// memory and no barrier: a CPU device pays for a barrier by switching between lanes.
layout(local_size_x = 8) in;  // one tile, a row a lane: the tile, and so every load, is uniform

struct Tile {
  vec4 grid;       // the grid's first cell corner u and v, its cells' width and height
  ivec4 cells;     // the tile's first cell x and y, one past its last x and y
  ivec4 lists;     // the target's list: first entry and length; then the occluders'
  ivec4 in_image;  // the grid's cells inside the image, x0, y0, x1, y1 (half open)
  uvec4 params;    // the jitter key's base, 1 for the inner grid, the far plane's inverse depth (float bits)
};

struct Triangle {
  vec4 rows[4];  // three edge functions and the inverse-depth plane; .w: bounds u0, v0, u1, v1
};

layout(std430, binding = 0) readonly buffer Tiles { Tile tiles[]; };
layout(std430, binding = 1) readonly buffer Entries { int entries[]; };
layout(std430, binding = 2) readonly buffer Triangles { Triangle triangles[]; };
layout(std430, binding = 3) writeonly buffer Rows { uint rows[]; };  // per tile, eight words

// Batches of more tiles than one dispatch may hold go in several dispatches.
layout(push_constant) uniform Push { int first_tile; } pc;

// An occluder must be nearer than the target by more than visibility.h's
// kContactTolerance of its depth: 1 / (1 - 1e-4) in inverse depth.
const float kInFront = 1.0001;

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

// The inverse depth at which the ray through p meets triangle tri, or 0 for none.
float inverseDepth(Triangle tri, vec3 p) {
  bool inside = dot(tri.rows[0].xyz, p) >= 0.0 && dot(tri.rows[1].xyz, p) >= 0.0 && dot(tri.rows[2].xyz, p) >= 0.0;
  return inside ? dot(tri.rows[3].xyz, p) : 0.0;
}

// The loops over triangles run in uniform control flow, every lane through the same
// list, with a lane's eight cells innermost: a CPU device then loads each triangle once
// for all its lanes.
void main() {
  int index = pc.first_tile + int(gl_WorkGroupID.x);
  Tile tile = tiles[index];
  int y = tile.cells.y + int(gl_LocalInvocationID.x);
  bool inner = tile.params.y == 1u;
  bool row_in_image = y >= tile.in_image.y && y < tile.in_image.w;
  vec3 p[8];
  bool counted[8];  // a cell of this tile, and of this grid's part of the plane
  for (int k = 0; k < 8; ++k) {
    int x = tile.cells.x + k;
    bool in_image = row_in_image && x >= tile.in_image.x && x < tile.in_image.z;
    counted[k] = y < tile.cells.w && x < tile.cells.z && inner == in_image;  // outer cells inside the image are the inner grid's
    uint key = tile.params.x + 2u * uint(y * 65536 + x);
    p[k] = vec3(tile.grid.xy + (vec2(x, y) + vec2(jitter(key), jitter(key + 1u))) * tile.grid.zw, 1.0);
  }
  float inverse_far = uintBitsToFloat(tile.params.z);
  float nearest[8] = float[8](0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);  // the target's inverse depth, 0 for a miss
  for (int i = 0; i < tile.lists.y; ++i) {
    Triangle tri = triangles[entries[tile.lists.x + i]];
    for (int k = 0; k < 8; ++k) {
      float w = inverseDepth(tri, p[k]);
      if (w > inverse_far) nearest[k] = max(nearest[k], w);
    }
  }
  bool hidden[8] = bool[8](false, false, false, false, false, false, false, false);
  for (int i = 0; i < tile.lists.w; ++i) {
    Triangle tri = triangles[entries[tile.lists.z + i]];
    for (int k = 0; k < 8; ++k) hidden[k] = hidden[k] || inverseDepth(tri, p[k]) > nearest[k] * kInFront;
  }
  uint inside = 0u, unoccluded = 0u, outside = 0u;
  for (int k = 0; k < 8; ++k) {
    if (!counted[k] || nearest[k] == 0.0) continue;
    if (!inner) {
      ++outside;
    } else {
      ++inside;
      if (!hidden[k]) ++unoccluded;
    }
  }
  rows[8 * index + int(gl_LocalInvocationID.x)] = inside | unoccluded << 8 | outside << 16;
}

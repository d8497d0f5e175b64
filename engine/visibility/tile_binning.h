#pragma once
// The host's half of the visibility ray pass: sample grids over a target's projection,
// cut into 8 x 8 tiles of cells, each with the lists of the projected triangles that
// reach it (a tile binning, as a tiled rasteriser does). A tile that no target triangle
// reaches is dropped; one that a target triangle covers and no occluder reaches is
// counted here. Only the rest go to the GPU. Binning on the GPU would cost a barrier
// per tile, which a CPU device pays dearly for.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/geometry/camera.h"
#include "engine/visibility/screen_triangles.h"
#include "engine/visibility/view_geometry.h"

namespace sensable::visibility {

// Cells over a region of the image plane, framebuffer coordinates.
struct SampleGrid {
  double u0 = 0, v0 = 0, du = 1, dv = 1;  // the first cell's corner, the cells' size
  int nx = 0, ny = 0;
  bool empty() const { return nx == 0 || ny == 0; }
};

// About `samples` cells over `region`, one sample each, whose edges fall on the image's
// borders (width / du and height / dv are whole numbers): a cell lies wholly inside the
// image or wholly outside it.
SampleGrid gridOver(const PlaneRegion& region, int samples, const geometry::CameraModel& camera);

// visibility_rays.comp's Tile, std430.
struct GpuTile {
  float grid[4];              // u0, v0, du, dv
  std::int32_t cells[4];      // the tile's first cell x, y, and one past its last x, y
  std::int32_t lists[4];      // the target's list: first entry, length; the occluders'
  std::int32_t in_image[4];   // the cells of the grid inside the image: x0, y0, x1, y1 (half open)
  std::uint32_t params[4];    // the jitter key's base, 1 for the inner grid, the far plane's inverse depth (bits), 0
};
static_assert(sizeof(GpuTile) == 80);

// Per candidate: inner cells that meet the target, those that nothing hides, and outer
// cells outside the image that meet it.
using CellCounts = std::array<std::uint64_t, 3>;

struct TileBatch {
  std::vector<GpuTile> tiles;
  std::vector<std::int32_t> entries;    // the tiles' lists: indices into the triangles
  std::vector<std::int32_t> candidate;  // per tile
  std::vector<CellCounts> counted;      // per candidate, the tiles counted on the host

  void clear();
};

struct GridTriangles {
  std::span<const ScreenTriangle> all;  // the batch's triangles
  int target_first = 0, target_count = 0;
  int occluder_first = 0, occluder_count = 0;  // none for the outer grid
};

// Bins one grid (0: inner, 1: outer) of a candidate into `batch`, whose counted.back()
// is that candidate's; `candidate`, its index in the whole batch, seeds the jitter.
void binGrid(int candidate, int which, const SampleGrid& grid, const GridTriangles& triangles, const geometry::CameraModel& camera,
             double far_plane, TileBatch& batch);

// Appends a batch staged apart (the next candidates, their triangles stored after
// `triangle_offset` others) to `batch`.
void appendBatch(const TileBatch& part, std::int32_t triangle_offset, TileBatch& batch);

// The per-row words the pass writes back (three 8-bit counts each, eight rows a tile),
// added to the host's counts per candidate.
std::vector<CellCounts> totalCounts(const TileBatch& batch, const std::uint32_t* row_words);

}  // namespace sensable::visibility

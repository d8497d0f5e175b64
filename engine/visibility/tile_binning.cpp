#include "engine/visibility/tile_binning.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace sensable::visibility {

SampleGrid gridOver(const PlaneRegion& region, int samples, const geometry::CameraModel& camera) {
  SampleGrid grid;
  if (region.empty()) return grid;
  const double step = std::sqrt((region.u1 - region.u0) * (region.v1 - region.v0) / samples);
  grid.du = camera.width / std::max(1.0, std::round(camera.width / step));
  grid.dv = camera.height / std::max(1.0, std::round(camera.height / step));
  // Cell indices of the region's edges; the tolerance keeps an edge on a cell boundary
  // (the image's border) from opening a cell beyond it.
  constexpr double kOnBoundary = 1e-9;
  const double i0 = std::floor(region.u0 / grid.du + kOnBoundary), j0 = std::floor(region.v0 / grid.dv + kOnBoundary);
  grid.nx = std::max(1, int(std::ceil(region.u1 / grid.du - kOnBoundary) - i0));
  grid.ny = std::max(1, int(std::ceil(region.v1 / grid.dv - kOnBoundary) - j0));
  grid.u0 = i0 * grid.du;
  grid.v0 = j0 * grid.dv;
  return grid;
}

void TileBatch::clear() {
  tiles.clear();
  entries.clear();
  candidate.clear();
  counted.clear();
}

namespace {

constexpr int kTile = 8;  // cells per tile side; the pass's lanes are laid out for it

// The least of an affine function f over a rectangle.
double leastOver(const float* f, double u0, double v0, double u1, double v1) {
  return double(f[2]) + double(f[0]) * (f[0] >= 0 ? u0 : u1) + double(f[1]) * (f[1] >= 0 ? v0 : v1);
}

struct TileLayout {
  const SampleGrid& grid;
  int across = 0, down = 0;
  explicit TileLayout(const SampleGrid& g) : grid(g), across((g.nx + kTile - 1) / kTile), down((g.ny + kTile - 1) / kTile) {}

  // The tiles a triangle's bounds reach, as [x0, x1] x [y0, y1]; false for none.
  bool reached(const ScreenTriangle& t, int& x0, int& y0, int& x1, int& y1) const {
    const double tile_u = kTile * grid.du, tile_v = kTile * grid.dv;
    const double a = (t.rows[0][3] - grid.u0) / tile_u, b = (t.rows[1][3] - grid.v0) / tile_v;
    const double c = (t.rows[2][3] - grid.u0) / tile_u, d = (t.rows[3][3] - grid.v0) / tile_v;
    if (!(c >= 0 && d >= 0 && a < across && b < down)) return false;
    x0 = std::max(0, int(std::floor(a))), y0 = std::max(0, int(std::floor(b)));
    x1 = std::min(across - 1, int(std::floor(c))), y1 = std::min(down - 1, int(std::floor(d)));
    return true;
  }
  // The tile's cells, [x0, x1) x [y0, y1).
  std::array<int, 4> cells(int tile) const {
    const int x = tile % across * kTile, y = tile / across * kTile;
    return {x, y, std::min(x + kTile, grid.nx), std::min(y + kTile, grid.ny)};
  }
};

// Calls visit(tile) for each tile that triangle t's bounds reach.
template <typename Visit>
void forReachedTiles(const TileLayout& layout, const ScreenTriangle& t, Visit&& visit) {
  int x0, y0, x1, y1;
  if (!layout.reached(t, x0, y0, x1, y1)) return;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) visit(y * layout.across + x);
}

}  // namespace

void binGrid(int candidate, int which, const SampleGrid& grid, const GridTriangles& triangles, const geometry::CameraModel& camera,
             double far_plane, TileBatch& batch) {
  if (grid.empty() || triangles.target_count == 0) return;
  const TileLayout layout(grid);
  const std::size_t tile_count = std::size_t(layout.across) * std::size_t(layout.down);
  std::vector<int> targets(tile_count, 0), occluders(tile_count, 0);
  std::vector<char> covered(tile_count, 0);
  const double inverse_far = 1.0 / far_plane;
  for (int i = 0; i < triangles.target_count; ++i) {
    const ScreenTriangle& t = triangles.all[std::size_t(triangles.target_first + i)];
    forReachedTiles(layout, t, [&](int tile) {
      ++targets[std::size_t(tile)];
      const auto [x0, y0, x1, y1] = layout.cells(tile);
      const double u0 = grid.u0 + x0 * grid.du, v0 = grid.v0 + y0 * grid.dv, u1 = grid.u0 + x1 * grid.du, v1 = grid.v0 + y1 * grid.dv;
      if (leastOver(t.rows[0], u0, v0, u1, v1) >= 0 && leastOver(t.rows[1], u0, v0, u1, v1) >= 0 &&
          leastOver(t.rows[2], u0, v0, u1, v1) >= 0 && leastOver(t.rows[3], u0, v0, u1, v1) > inverse_far)
        covered[std::size_t(tile)] = 1;
    });
  }
  for (int i = 0; i < triangles.occluder_count; ++i)
    forReachedTiles(layout, triangles.all[std::size_t(triangles.occluder_first + i)], [&](int tile) { ++occluders[std::size_t(tile)]; });

  // The grid's cells inside the image: its lines fall on the image's borders.
  const std::int32_t in_x0 = std::clamp(int(std::lround(-grid.u0 / grid.du)), 0, grid.nx);
  const std::int32_t in_y0 = std::clamp(int(std::lround(-grid.v0 / grid.dv)), 0, grid.ny);
  const std::int32_t in_x1 = std::clamp(int(std::lround((camera.width - grid.u0) / grid.du)), 0, grid.nx);
  const std::int32_t in_y1 = std::clamp(int(std::lround((camera.height - grid.v0) / grid.dv)), 0, grid.ny);
  CellCounts& counted = batch.counted.back();
  std::vector<int> first_entry(tile_count, -1);
  for (std::size_t tile = 0; tile < tile_count; ++tile) {
    if (targets[tile] == 0) continue;  // no sample meets the target
    const auto [x0, y0, x1, y1] = layout.cells(int(tile));
    if (which == 1 && x0 >= in_x0 && x1 <= in_x1 && y0 >= in_y0 && y1 <= in_y1) continue;  // the inner grid's cells
    if (covered[tile] && occluders[tile] == 0) {
      const std::uint64_t cells = std::uint64_t(x1 - x0) * std::uint64_t(y1 - y0);
      if (which == 0) {
        counted[0] += cells;
        counted[1] += cells;
      } else {
        const std::uint64_t inside = std::uint64_t(std::max(0, std::min(x1, in_x1) - std::max(x0, in_x0))) *
                                     std::uint64_t(std::max(0, std::min(y1, in_y1) - std::max(y0, in_y0)));
        counted[2] += cells - inside;
      }
      continue;
    }
    first_entry[tile] = int(batch.entries.size());
    GpuTile record{};
    record.grid[0] = float(grid.u0), record.grid[1] = float(grid.v0), record.grid[2] = float(grid.du), record.grid[3] = float(grid.dv);
    record.cells[0] = x0, record.cells[1] = y0, record.cells[2] = x1, record.cells[3] = y1;
    record.lists[0] = first_entry[tile], record.lists[1] = targets[tile];
    record.lists[2] = first_entry[tile] + targets[tile], record.lists[3] = occluders[tile];
    record.in_image[0] = in_x0, record.in_image[1] = in_y0, record.in_image[2] = in_x1, record.in_image[3] = in_y1;
    record.params[0] = (std::uint32_t(candidate) * 2u + std::uint32_t(which)) * 2097152u;
    record.params[1] = which == 0 ? 1u : 0u;
    record.params[2] = std::bit_cast<std::uint32_t>(float(inverse_far));
    batch.tiles.push_back(record);
    batch.candidate.push_back(candidate);
    batch.entries.resize(batch.entries.size() + std::size_t(targets[tile] + occluders[tile]));
    occluders[tile] = targets[tile];  // from here on: the next free slot of the tile's list
    targets[tile] = 0;
  }
  const auto fill = [&](int first, int count, bool target) {
    for (int i = 0; i < count; ++i)
      forReachedTiles(layout, triangles.all[std::size_t(first + i)], [&](int tile) {
        if (first_entry[std::size_t(tile)] < 0) return;
        int& slot = target ? targets[std::size_t(tile)] : occluders[std::size_t(tile)];
        batch.entries[std::size_t(first_entry[std::size_t(tile)] + slot++)] = first + i;
      });
  };
  fill(triangles.target_first, triangles.target_count, true);
  fill(triangles.occluder_first, triangles.occluder_count, false);
}

void appendBatch(const TileBatch& part, std::int32_t triangle_offset, TileBatch& batch) {
  const auto entry_offset = std::int32_t(batch.entries.size());
  for (GpuTile tile : part.tiles) {
    tile.lists[0] += entry_offset;
    tile.lists[2] += entry_offset;
    batch.tiles.push_back(tile);
  }
  for (const std::int32_t entry : part.entries) batch.entries.push_back(entry + triangle_offset);
  batch.candidate.insert(batch.candidate.end(), part.candidate.begin(), part.candidate.end());
  batch.counted.insert(batch.counted.end(), part.counted.begin(), part.counted.end());
}

std::vector<CellCounts> totalCounts(const TileBatch& batch, const std::uint32_t* row_words) {
  std::vector<CellCounts> total = batch.counted;
  for (std::size_t tile = 0; tile < batch.tiles.size(); ++tile) {
    CellCounts& to = total[std::size_t(batch.candidate[tile])];
    for (int row = 0; row < kTile; ++row) {
      const std::uint32_t word = row_words[tile * kTile + std::size_t(row)];
      to[0] += word & 0xffu;
      to[1] += (word >> 8) & 0xffu;
      to[2] += (word >> 16) & 0xffu;
    }
  }
  return total;
}

}  // namespace sensable::visibility

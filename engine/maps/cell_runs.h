#pragma once
// The cells a convex polygon overlaps, as one run of columns per row: a foot or a
// swept swing leg covers a few tens of runs, and per-row prefix sums and range-max
// tables answer each run in constant time.
#include <vector>

#include "engine/maps/grid_map.h"
#include "engine/maps/planar.h"

namespace sensable::maps {

struct CellRun {
  int row = 0, col_begin = 0, col_end = 0;  // columns [col_begin, col_end]
};

struct Coverage {
  std::vector<CellRun> runs;  // clipped to the map
  bool off_map = false;       // part of the polygon lies outside the map
};

// Every cell whose closed square shares a point with the closed polygon.
Coverage coveredCells(const Polygon& polygon, const GridGeometry& grid);

}  // namespace sensable::maps

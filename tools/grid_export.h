#pragma once
// A grid map's layers as files for analysis elsewhere: NumPy's .npy (float32, shape
// layers x rows x cols, row 0 at the map's lowest y; the layer names go in a
// companion .txt) or CSV (one row per cell: x, y of its centre, then a column per
// layer). NaN and inf are written as such. Both are written whole or not at all.
#include <string>

#include "engine/maps/grid_map.h"

namespace sensable::tools {

// By the extension of `path`: .npy (and PATH.txt naming the layers in order) or .csv.
// Throws InputError naming the path for another extension or a file that cannot be written.
void writeGridLayers(const maps::GridMap& map, const std::string& path);

}  // namespace sensable::tools

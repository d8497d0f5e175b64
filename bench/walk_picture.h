#pragma once
// A top-down picture of one walking run, like thesis Fig. 4.3: the terrain (darker is
// higher), keep-out cells, the obstacles where they ended, the footsteps taken (left
// blue, right green, unsafe ones red), the last plan's steps in outline, the start and
// the goals. Drawn with OpenCV, kept out of this header.
#include <string>

#include "bench/walk_sim.h"
#include "engine/maps/grid_map.h"

namespace sensable::bench {

// Throws InputError naming `path` when it cannot be written.
void writeWalkPicture(const std::string& path, const WalkScenario& scenario, const maps::GridMap& terrain, const WalkRun& run);

}  // namespace sensable::bench

#pragma once
// Sensors on the robot's head in the walking simulation (thesis ch. 5), which map the
// floor as the robot walks rather than track markers from above:
// - `perception: head-camera-homography` (§5.1): a gray camera at the robot's camera
//   height, pitched down, its frames warped onto a floor mosaic through the ground
//   homography of its known pose; obstacles segmented from the mosaic become the
//   planner's occupancy layer. Newer views overwrite what the mosaic had.
// - `perception: range-sensor` (§5.2): a time-of-flight depth sensor at the same place,
//   its depth images accumulated into a height map (the highest point per cell,
//   median filtered), which becomes the planner's terrain.
// Both are rendered by the project's renderer from the simulated world (floor, marker
// prisms, and a terrain scene's models) and run on the GPU passes of FloorMosaic and
// GpuRangeHeightMap. The robot's pose comes from its odometry (the camera is
// "localised"); moving obstacles are mapped where they were seen, not tracked.
#include <memory>
#include <vector>

#include "bench/walk_perception.h"
#include "bench/walk_scenario.h"

namespace sensable::gpu {
class Context;
}

namespace sensable::bench {

// `terrain` is the true terrain (for the range sensor's accuracy); `first` the world
// at the start, from which the head camera samples the floor's gray range.
std::unique_ptr<WalkPerception> makeHeadSensorSim(gpu::Context& context, const WalkScenario& scenario,
                                                  const std::vector<maps::Obstacle>& obstacles, const maps::GridMap& terrain,
                                                  const WorldView& first);

}  // namespace sensable::bench

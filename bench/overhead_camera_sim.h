#pragma once
// The ASIMO overhead camera in the walking simulation (thesis §4.2-4.6,
// `perception: overhead-camera`): the simulated room is rendered by the project's
// renderer from a camera above the middle of the map - a textured gray floor, every
// obstacle a prism topped by a red marker, the goal a green disc, and the robot a
// dark box whose top carries a yellow front and a blue back marker, hiding the floor
// under and behind it. The frames get lens distortion and noise and go to the
// pipeline as UYVY, in the camera's rate. Its colour classes are sampled from a first
// frame before the run, from pixels the renderer's object ids say are markers, as
// the thesis's thresholds were "sampled a priori".
#include <memory>
#include <vector>

#include "bench/walk_perception.h"
#include "bench/walk_scenario.h"

namespace sensable::gpu {
class Context;
}

namespace sensable::bench {

// `first` is the world the colours are sampled from: the start, before the run.
// Refuses a map the camera cannot see whole.
std::unique_ptr<WalkPerception> makeOverheadCameraSim(gpu::Context& context, const WalkScenario& scenario,
                                                      const std::vector<maps::Obstacle>& obstacles, const WorldView& first);

}  // namespace sensable::bench

#pragma once
// Tracks a rendered sequence: the tests' way to run the whole tracker on synthetic
// frames with ground truth.
#include <Eigen/Geometry>

#include <functional>
#include <string>
#include <vector>

#include "engine/geometry/camera.h"
#include "engine/render/renderer.h"
#include "engine/render/scene.h"
#include "engine/render/trajectory.h"
#include "engine/track/tracker.h"

namespace sensable::test {

struct TrackedFrame {
  std::vector<track::ObjectResult> results;
  std::vector<Eigen::Isometry3d> truth;  // cam_T_obj per named object
};

// Renders `scene` along `samples` (plus per-frame extra instances, e.g. an occluder,
// whose model -1 stands for `extra_model`), adds Gaussian noise of `noise` grey levels
// (seeded, the same every run), tracks the named objects from their first true pose,
// and returns per frame and object the result and the true pose. With `known_occluders`
// the tracker is told where the rest of the scene and the extra instances are
// (Tracker's known occluders: a robot knows its links and its map); `max_extra` extra
// instances at most, then. With `restart_each_frame` every frame's fit starts from the
// true pose (Tracker::resetPose): independent trials of one fit, not a track.
std::vector<TrackedFrame> runTracker(const render::Scene& scene, const std::vector<std::string>& names,
                                     const std::vector<render::CameraSample>& samples, const geometry::CameraModel& camera,
                                     track::TrackerConfig config, double noise,
                                     const std::function<void(std::size_t, std::vector<render::Instance>&)>& extra = {},
                                     const render::Model* extra_model = nullptr, bool known_occluders = false, std::size_t max_extra = 1,
                                     bool restart_each_frame = false);

}  // namespace sensable::test

#pragma once
// The model-based 3D edge tracker of thesis chapter 6, for several objects at once.
// Per frame: EKF prediction, control nodes at the predicted poses, the GPU front end
// (conversion, undistortion, Canny) and a hidden-line depth render, then
// `outer_iterations` rounds of {GPU edge search, IRLS fit, pose update}, all in one
// frame graph (the fits are host passes between the searches). The first search drops
// the hidden nodes; the later ones search the visible nodes, moved to the refined
// poses. Then confidence, track state and the EKF update per object.
//
// Threading: a Tracker is used from one thread at a time; track() blocks until the
// frame's results are ready. Several Trackers may share a gpu::Context from different
// threads only if the Context's queue is not used concurrently (it is not internally
// synchronised).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/geometry/camera.h"
#include "engine/geometry/se3.h"
#include "engine/image/frontend.h"
#include "engine/render/model.h"
#include "engine/track/control_nodes.h"
#include "engine/track/edge_search.h"
#include "engine/track/irls.h"
#include "engine/track/pose_filter.h"

namespace sensable::gpu {
class Context;
}

namespace sensable::track {

enum class TrackState { Tracking, Degraded, Lost };
const char* trackStateName(TrackState state);

struct TrackedObject {
  std::string name;
  render::Model model;
  // None: the object starts inactive (not searched for, reported lost) until
  // Tracker::resetPose gives it a pose, as automatic initialisation does.
  std::optional<Eigen::Isometry3d> initial_cam_T_obj = Eigen::Isometry3d::Identity();
};

struct TrackerConfig {
  geometry::CameraModel camera;       // frames are undistorted with it
  image::PixelFormat format = image::PixelFormat::Gray8;
  image::CannyParams canny{1.0, 30, 90};
  // Upper bound on the front end's hysteresis sweep rounds (FrontendConfig), 1-32.
  // Rounds stop once one changes nothing; each round left after that still costs a
  // dispatch.
  int hysteresis_rounds = 10;
  int outer_iterations = 2;
  NodeOptions nodes;
  EdgeSearchOptions search;
  IrlsOptions irls;
  render::EdgeModelOptions edges;
  bool use_filter = true;
  PoseFilterOptions filter;
  double lost_below = 0.25;      // confidence under which an object is lost
  double degraded_below = 0.45;  // and under which it is degraded
  // The front end runs on the bounding box of the first iteration's nodes grown by
  // this many pixels beyond the search cutoff (-1: the whole frame): room for the
  // later iterations' nodes, which move with the first fit's correction. Its cost
  // follows the pixel count: 24 instead of 6 made a 640x480 stairs frame 7 % slower.
  int roi_margin = 6;
  int max_nodes = 4096;
  // Per-pass GPU timestamps in timings(). Off by default: on lavapipe each end-of-pass
  // timestamp flushes, which made a 640x480 frame 60 % slower in `bench track`.
  bool gpu_timestamps = false;
};

struct ObjectResult {
  Eigen::Isometry3d cam_T_obj = Eigen::Isometry3d::Identity();
  geometry::Vector6d twist = geometry::Vector6d::Zero();        // filter velocity (filter frame, per second)
  geometry::Matrix6d covariance = geometry::Matrix6d::Identity();  // of the pose, from the filter
  double confidence = 0;
  TrackState state = TrackState::Tracking;
  int nodes = 0;
};

// Host wall times of the last frame's stages, in milliseconds (thesis Table 6.1 rows).
// The GPU passes inside `graph` are in timings(); project and fit run as host passes
// inside it too, so graph >= project + fit (minus the first iteration's project).
struct StageTimings {
  double predict = 0;  // the filters' prediction
  double project = 0;  // control-node placement, then their reprojection every later iteration
  double fit = 0;      // Jacobians and IRLS, every iteration
  double graph = 0;    // the frame graph: upload, front end, searches, readbacks, host passes
  double filter = 0;   // confidence and the filters' update
  double total = 0;
};

class Tracker {
 public:
  // `occluders`: surfaces the tracker knows but does not track, such as the robot's
  // own links or the mapped scene. They hide control nodes in the hidden-line test
  // wherever setOccluderPose has placed them, and are never searched for.
  Tracker(gpu::Context& context, const TrackerConfig& config, std::vector<TrackedObject> objects,
          std::vector<render::Model> occluders = {});
  ~Tracker();
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;

  // One frame in the configured pixel format; timestamps in seconds, increasing.
  std::vector<ObjectResult> track(std::span<const std::uint8_t> frame, double timestamp);

  // An inactive object is not searched for (no nodes, no occlusion) and is reported
  // lost, keeping its last pose: for an object that is being re-acquired.
  void setActive(std::size_t object, bool active);
  bool active(std::size_t object) const;
  // Restarts an object from a pose found elsewhere (initialisation), forgetting its
  // filter's motion, and makes it active.
  void resetPose(std::size_t object, const Eigen::Isometry3d& cam_T_obj);
  // Where a known occluder is from the next frame on (camera frame), or none: not
  // drawn. The caller moves it as the robot or the camera moves.
  void setOccluderPose(std::size_t occluder, const std::optional<Eigen::Isometry3d>& cam_T_occluder);

  const TrackerConfig& config() const;
  // Per-pass times of the last frame (front end, searches, fits).
  const graph::FrameTimings& timings() const;
  const StageTimings& stageTimings() const;
  // Turns the per-pass GPU timestamps on or off from the next frame on, so that a
  // benchmark can time some frames pass by pass and the rest undisturbed.
  void setGpuTimestamps(bool enabled);
  // The control nodes of the last outer iteration and their IRLS weights (overlays).
  const std::vector<ControlNode>& lastNodes() const;
  const std::vector<double>& lastWeights() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace sensable::track

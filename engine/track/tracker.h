#pragma once
// The model-based 3D edge tracker of thesis chapter 6, for several objects at once.
// Per frame: EKF prediction, the GPU front end (conversion, undistortion, Canny) and
// `outer_iterations` rounds of {hidden-line render, control nodes, GPU edge search,
// IRLS fit, pose update}, all in one frame graph (the fits are host passes between
// the searches); then confidence, track state and the EKF update per object.
//
// Threading: a Tracker is used from one thread at a time; track() blocks until the
// frame's results are ready. Several Trackers may share a gpu::Context from different
// threads only if the Context's queue is not used concurrently (it is not internally
// synchronised).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>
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
  Eigen::Isometry3d initial_cam_T_obj = Eigen::Isometry3d::Identity();
};

struct TrackerConfig {
  geometry::CameraModel camera;       // frames are undistorted with it
  image::PixelFormat format = image::PixelFormat::Gray8;
  image::CannyParams canny{1.0, 30, 90};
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
  // this many pixels beyond the search cutoff (-1: the whole frame).
  int roi_margin = 24;
  int max_nodes = 4096;
};

struct ObjectResult {
  Eigen::Isometry3d cam_T_obj = Eigen::Isometry3d::Identity();
  geometry::Vector6d twist = geometry::Vector6d::Zero();        // filter velocity (filter frame, per second)
  geometry::Matrix6d covariance = geometry::Matrix6d::Identity();  // of the pose, from the filter
  double confidence = 0;
  TrackState state = TrackState::Tracking;
  int nodes = 0;
};

class Tracker {
 public:
  Tracker(gpu::Context& context, const TrackerConfig& config, std::vector<TrackedObject> objects);
  ~Tracker();
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;

  // One frame in the configured pixel format; timestamps in seconds, increasing.
  std::vector<ObjectResult> track(std::span<const std::uint8_t> frame, double timestamp);

  const TrackerConfig& config() const;
  // Per-pass times of the last frame (front end, searches, fits).
  const graph::FrameTimings& timings() const;
  // The control nodes of the last outer iteration and their IRLS weights (overlays).
  const std::vector<ControlNode>& lastNodes() const;
  const std::vector<double>& lastWeights() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace sensable::track

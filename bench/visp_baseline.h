#pragma once
// ViSP's model-based edge tracker (vpMbGenericTracker with EDGE_TRACKER) as the
// tracking benchmark's baseline, behind a plain interface so that no ViSP header
// reaches the rest of the bench. It is compiled only when Debian's libvisp-mbt-dev
// is present; otherwise constructing a VispTracker throws, saying so.
#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <string>

#include "engine/geometry/camera.h"

namespace sensable::bench {

struct VispSettings {
  std::string config_xml;  // a ViSP tracker file (<ecm>, <face>; its <camera> is ignored), or empty
  int sample_step = 0;     // moving-edge sample step in pixels (0: keep the file's or ViSP's)
  int range = 0;           // moving-edge search range in pixels (0: keep)
  bool klt = false;        // edge and KLT point features together, instead of edges only
};

class VispTracker {
 public:
  // The model file is .cao or .wrl; the camera must have no distortion (ViSP's own
  // distortion model differs); tracking starts at `initial_cam_T_obj`. Throws
  // std::runtime_error with the reason it cannot run.
  VispTracker(const std::string& model_path, const geometry::CameraModel& camera, const Eigen::Isometry3d& initial_cam_T_obj,
              const VispSettings& settings);
  ~VispTracker();
  VispTracker(const VispTracker&) = delete;
  VispTracker& operator=(const VispTracker&) = delete;

  // One 8-bit frame, width x height, tightly packed: the first initialises the tracker
  // at the initial pose, later ones track. Returns the wall milliseconds ViSP took.
  double track(const std::uint8_t* frame);
  Eigen::Isometry3d pose() const;
  int movingEdges() const;  // sites tracked in the last frame

  static std::string version();  // empty when ViSP is absent

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace sensable::bench

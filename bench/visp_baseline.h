#pragma once
// ViSP's model-based edge tracker (vpMbGenericTracker with EDGE_TRACKER) as the
// tracking benchmark's baseline, behind a plain interface so that no ViSP header
// reaches the rest of the bench. It is compiled only when Debian's libvisp-mbt-dev
// is present; otherwise vispAvailable() is false and runVisp() says it skipped.
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

#include "engine/geometry/camera.h"

namespace sensable::bench {

struct VispSettings {
  std::string config_xml;  // a ViSP tracker file (<ecm>, <face>; its <camera> is ignored), or empty
  int sample_step = 0;     // moving-edge sample step in pixels (0: keep the file's or ViSP's)
  int range = 0;           // moving-edge search range in pixels (0: keep)
};

struct VispRun {
  std::string skipped;                  // why it did not run; empty when it did
  std::vector<double> ms;               // per frame after the first (init) one
  std::vector<Eigen::Isometry3d> poses; // cam_T_obj per frame, the first being the initial pose
  std::vector<double> features;         // moving-edge sites tracked per frame after the first
};

bool vispAvailable();
std::string vispVersion();

// Tracks 8-bit frames (width x height, tightly packed) with the model file (.cao or
// .wrl) from `cam_T_obj`. The camera must have no distortion (ViSP's own model differs).
VispRun runVisp(const std::string& model_path, const geometry::CameraModel& camera, const std::vector<const std::uint8_t*>& frames,
                const Eigen::Isometry3d& cam_T_obj, const VispSettings& settings);

}  // namespace sensable::bench

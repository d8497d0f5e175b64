#include "bench/visp_baseline.h"

#include <visp3/core/vpConfig.h>
#include <visp3/core/vpImage.h>
#include <visp3/mbt/vpMbGenericTracker.h>

#include <chrono>
#include <cstring>
#include <exception>
#include <string>

namespace sensable::bench {
namespace {

vpHomogeneousMatrix toVisp(const Eigen::Isometry3d& pose) {
  vpHomogeneousMatrix m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[r][c] = pose.matrix()(r, c);
  return m;
}

Eigen::Isometry3d fromVisp(const vpHomogeneousMatrix& m) {
  Eigen::Matrix4d out;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out(r, c) = m[r][c];
  return Eigen::Isometry3d(out);
}

}  // namespace

bool vispAvailable() { return true; }

std::string vispVersion() {
  return std::to_string(VISP_VERSION_MAJOR) + "." + std::to_string(VISP_VERSION_MINOR) + "." + std::to_string(VISP_VERSION_PATCH);
}

VispRun runVisp(const std::string& model_path, const geometry::CameraModel& camera, const std::vector<const std::uint8_t*>& frames,
                const Eigen::Isometry3d& cam_T_obj, const VispSettings& settings) {
  VispRun run;
  if (camera.hasDistortion()) {
    run.skipped = "the camera has distortion coefficients, which ViSP models differently";
    return run;
  }
  if (frames.empty()) {
    run.skipped = "no frames";
    return run;
  }
  try {
    vpMbGenericTracker tracker(1, vpMbGenericTracker::EDGE_TRACKER);
    if (!settings.config_xml.empty()) tracker.loadConfigFile(settings.config_xml, false);
    // The camera and model are ours, so both trackers see the same geometry.
    tracker.setCameraParameters(vpCameraParameters(camera.fx, camera.fy, camera.cx, camera.cy));
    if (settings.sample_step > 0 || settings.range > 0) {
      vpMe me = tracker.getMovingEdge();
      if (settings.sample_step > 0) me.setSampleStep(settings.sample_step);
      if (settings.range > 0) me.setRange(static_cast<unsigned>(settings.range));
      tracker.setMovingEdge(me);
    }
    tracker.setDisplayFeatures(false);
    tracker.loadModel(model_path);
    vpImage<unsigned char> image(static_cast<unsigned>(camera.height), static_cast<unsigned>(camera.width));
    vpHomogeneousMatrix pose = toVisp(cam_T_obj);
    for (std::size_t i = 0; i < frames.size(); ++i) {
      std::memcpy(image.bitmap, frames[i], std::size_t(camera.width) * std::size_t(camera.height));
      const auto t0 = std::chrono::steady_clock::now();
      if (i == 0) tracker.initFromPose(image, pose);
      else tracker.track(image);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (i > 0) {
        run.ms.push_back(ms);
        run.features.push_back(double(tracker.getNbFeaturesEdge()));
      }
      tracker.getPose(pose);
      run.poses.push_back(fromVisp(pose));
    }
  } catch (const std::exception& e) {  // vpException derives from std::exception
    run.skipped = std::string("ViSP failed: ") + e.what();
    run.ms.clear();
    run.poses.clear();
  }
  return run;
}

}  // namespace sensable::bench

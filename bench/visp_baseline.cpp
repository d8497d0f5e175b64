#include "bench/visp_baseline.h"

#include <visp3/core/vpConfig.h>
#include <visp3/core/vpImage.h>
#include <visp3/mbt/vpMbGenericTracker.h>

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>

namespace sensable::bench {
namespace {

vpHomogeneousMatrix toVisp(const Eigen::Isometry3d& pose) {
  vpHomogeneousMatrix m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[r][c] = pose.matrix()(r, c);
  return m;
}

}  // namespace

struct VispTracker::Impl {
  explicit Impl(bool klt)
      : tracker(1, klt ? vpMbGenericTracker::EDGE_TRACKER | vpMbGenericTracker::KLT_TRACKER : vpMbGenericTracker::EDGE_TRACKER) {}
  vpMbGenericTracker tracker;
  vpImage<unsigned char> image;
  vpHomogeneousMatrix initial_pose;
  bool started = false;
};

VispTracker::VispTracker(const std::string& model_path, const geometry::CameraModel& camera,
                         const Eigen::Isometry3d& initial_cam_T_obj, const VispSettings& settings)
    : impl_(std::make_unique<Impl>(settings.klt)) {
  impl_->initial_pose = toVisp(initial_cam_T_obj);
  if (camera.hasDistortion()) throw std::runtime_error("the camera has distortion coefficients, which ViSP models differently");
  try {
    vpMbGenericTracker& t = impl_->tracker;
    if (!settings.config_xml.empty()) t.loadConfigFile(settings.config_xml, false);
    // The camera and model are ours, so both trackers see the same geometry.
    t.setCameraParameters(vpCameraParameters(camera.fx, camera.fy, camera.cx, camera.cy));
    if (settings.sample_step > 0 || settings.range > 0) {
      vpMe me = t.getMovingEdge();
      if (settings.sample_step > 0) me.setSampleStep(settings.sample_step);
      if (settings.range > 0) me.setRange(static_cast<unsigned>(settings.range));
      t.setMovingEdge(me);
    }
    if (settings.klt && settings.config_xml.empty()) {
      // ViSP's tutorial settings for its model-based KLT tracker.
      vpKltOpencv klt;
      klt.setMaxFeatures(300);
      klt.setWindowSize(5);
      klt.setQuality(0.015);
      klt.setMinDistance(8);
      klt.setHarrisFreeParameter(0.01);
      klt.setBlockSize(3);
      klt.setPyramidLevels(3);
      t.setKltOpencv(klt);
      t.setKltMaskBorder(5);
    }
    t.setDisplayFeatures(false);
    t.loadModel(model_path);
    impl_->image.resize(static_cast<unsigned>(camera.height), static_cast<unsigned>(camera.width));
  } catch (const vpException& e) {
    throw std::runtime_error(std::string("ViSP refused the set-up: ") + e.what());
  }
}

VispTracker::~VispTracker() = default;

double VispTracker::track(const std::uint8_t* frame) {
  Impl& m = *impl_;
  std::memcpy(m.image.bitmap, frame, std::size_t(m.image.getWidth()) * m.image.getHeight());
  const auto t0 = std::chrono::steady_clock::now();
  try {
    if (!m.started) m.tracker.initFromPose(m.image, m.initial_pose);
    else m.tracker.track(m.image);
  } catch (const vpException& e) {
    throw std::runtime_error(std::string("ViSP failed to track: ") + e.what());
  }
  m.started = true;
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Eigen::Isometry3d VispTracker::pose() const {
  vpHomogeneousMatrix pose;
  impl_->tracker.getPose(pose);
  Eigen::Matrix4d out;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out(r, c) = pose[r][c];
  return Eigen::Isometry3d(out);
}

int VispTracker::movingEdges() const { return int(impl_->tracker.getNbFeaturesEdge()); }

std::string VispTracker::version() {
  return std::to_string(VISP_VERSION_MAJOR) + "." + std::to_string(VISP_VERSION_MINOR) + "." + std::to_string(VISP_VERSION_PATCH);
}

}  // namespace sensable::bench

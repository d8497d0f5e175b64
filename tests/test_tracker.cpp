// The tracker end to end on a synthetic sequence with ground truth.
#include <opencv2/imgcodecs.hpp>
#include <functional>
#include <opencv2/imgproc.hpp>

#include "engine/render/model_loaders.h"
#include "engine/render/renderer.h"
#include "engine/render/shapes.h"
#include "engine/render/scene.h"
#include "engine/render/sequence.h"
#include "engine/render/trajectory.h"
#include "engine/track/tracker.h"
#include "tests/support/gpu_test.h"
#include "tests/support/tracker_run.h"

using namespace sensable;

namespace {

double rotationErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180 / M_PI;
}

using test::runTracker;
using Frame = test::TrackedFrame;

// A 30 fps trajectory of the given type, aimed at the scene's tracked objects.
std::vector<render::CameraSample> sceneTrajectory(const render::Scene& scene, const std::string& type, double duration) {
  render::TrajectoryOptions t;
  t.type = type;
  t.fps = 30;
  t.duration = duration;
  t.target = render::sceneTarget(scene);
  return render::makeTrajectory(t);
}

}  // namespace

GPU_TEST_CASE("the tracker follows the white stairs around the whole 23 s semicircle", "[track][tracker]") {
  const render::Scene scene = render::loadScene(std::string(SENSABLE_SCENES_DIR) + "/stairs_white.json");
  const auto samples = sceneTrajectory(scene, "semicircle", 23);
  for (const auto& [w, h] : {std::pair{640, 480}, std::pair{1024, 768}}) {
    const geometry::CameraModel camera{w, h, 0.94 * w, 0.94 * w, (w - 1) / 2.0, (h - 1) / 2.0, {}};
    const auto frames = runTracker(scene, {"stairs"}, samples, camera, track::TrackerConfig{}, 2.0);
    double sum_translation = 0, sum_rotation = 0, worst_confidence = 1;
    int lost = 0;
    for (const auto& f : frames) {
      const auto& result = f.results[0];
      sum_translation += (result.cam_T_obj.translation() - f.truth[0].translation()).norm() / f.truth[0].translation().norm();
      sum_rotation += rotationErrorDeg(result.cam_T_obj, f.truth[0]);
      worst_confidence = std::min(worst_confidence, result.confidence);
      lost += result.state == track::TrackState::Lost;
    }
    const double n = double(frames.size());
    INFO(w << "x" << h << ", " << frames.size() << " frames: mean translation error " << 100 * sum_translation / n
           << " % of distance, rotation " << sum_rotation / n << " deg, worst confidence " << worst_confidence);
    CHECK(frames.size() == 690);
    CHECK(lost == 0);
    // Measured 0.032 / 0.041 % and 0.064 / 0.076 degrees (640x480 / 1024x768).
    CHECK(sum_translation / n < 0.0015);
    CHECK(sum_rotation / n < 0.25);
  }
}

GPU_TEST_CASE("the real ViSP cube sequence is tracked to the end", "[track][tracker][real]") {
  const std::string dir = "/usr/share/visp-images-data/ViSP-images/mbt/";
  const geometry::CameraModel camera{640, 480, 547.7367575, 542.0744058, 338.7036994, 234.5083345, {}};  // cube.xml
  // cube.0.pos: translation, then the rotation as theta u.
  const Eigen::Vector3d theta_u(2.100485509, 1.146812236, -0.4560126437);
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.linear() = Eigen::AngleAxisd(theta_u.norm(), theta_u.normalized()).toRotationMatrix();
  start.translation() = Eigen::Vector3d(0.02231950571, 0.1071368004, 0.5071128378);
  track::TrackerConfig config;
  config.camera = camera;
  track::Tracker tracker(test::context(), config, {{"cube", render::loadModel(dir + "cube.cao"), start}});
  int lost = 0, frames = 0;
  double min_confidence = 1, sum_confidence = 0;
  for (int i = 0;; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "cube/image%04d.pgm", i);
    const cv::Mat gray = cv::imread(dir + name, cv::IMREAD_GRAYSCALE);
    if (gray.empty()) break;
    const auto r = tracker.track({gray.data, gray.total()}, i / 30.0);
    lost += r[0].state == track::TrackState::Lost;
    min_confidence = std::min(min_confidence, r[0].confidence);
    sum_confidence += r[0].confidence;
    ++frames;
  }
  INFO(frames << " frames, " << lost << " lost, confidence mean " << sum_confidence / frames << " min " << min_confidence);
  CHECK(frames == 218);
  CHECK(lost == 0);
}

GPU_TEST_CASE("a static camera 15 cm from a small box sees sub-millimetre jitter", "[track][tracker]") {
  const render::Scene scene = render::parseScene(R"({"objects": [
    {"name": "small_box", "shape": {"type": "box", "size": [0.05, 0.04, 0.03]}, "material": {"colour": [0.95, 0.95, 0.9]}},
    {"name": "floor", "tracked": false, "shape": {"type": "plane", "size": [2, 2]}, "material": {"colour": [0.35, 0.35, 0.4]}}]})",
                                                 "small_box.json", ".");
  const Eigen::Vector3d target(0, 0, 0.015);
  std::vector<render::CameraSample> samples;
  for (int i = 0; i < 40; ++i) samples.push_back({i / 30.0, render::lookAt(target + Eigen::Vector3d(-0.12, -0.05, 0.07), target)});
  track::TrackerConfig config;
  config.filter.process_noise = 1e-5;  // a tripod: hardly any acceleration
  const geometry::CameraModel camera{640, 480, 600, 600, 319.5, 239.5, {}};
  // Steady state: the last 30 frames, after 10 frames for the filter to settle.
  const std::size_t settle = 10, n = samples.size() - settle;
  for (const bool filter : {true, false}) {
    config.use_filter = filter;
    const auto frames = runTracker(scene, {"small_box"}, samples, camera, config, 5.0);  // sigma 5 grey levels: a webcam
    // Spread about the mean pose: the mean translation, and the rotation mean as the
    // average of the rotation vectors relative to one frame (exact enough at this spread).
    Eigen::Vector3d mean_t = Eigen::Vector3d::Zero(), mean_w = Eigen::Vector3d::Zero();
    const Eigen::Matrix3d anchor = frames[settle].results[0].cam_T_obj.linear();
    for (std::size_t i = settle; i < frames.size(); ++i) {
      mean_t += frames[i].results[0].cam_T_obj.translation() / double(n);
      const Eigen::AngleAxisd relative(anchor.transpose() * frames[i].results[0].cam_T_obj.linear());
      mean_w += relative.angle() * relative.axis() / double(n);
    }
    const Eigen::Matrix3d mean_r = anchor * Eigen::AngleAxisd(mean_w.norm(), mean_w.normalized()).toRotationMatrix();
    double t2 = 0, r2 = 0;
    int lost = 0;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      lost += frames[i].results[0].state == track::TrackState::Lost;
      if (i < settle) continue;
      t2 += (frames[i].results[0].cam_T_obj.translation() - mean_t).squaredNorm();
      const double r = Eigen::AngleAxisd(mean_r.transpose() * frames[i].results[0].cam_T_obj.linear()).angle() * 180 / M_PI;
      r2 += r * r;
    }
    const double t_rms = std::sqrt(t2 / double(n)), r_rms = std::sqrt(r2 / double(n));
    const Eigen::Isometry3d& truth = frames.back().truth[0];
    const double bias_t = (mean_t - truth.translation()).norm();
    const double bias_r = Eigen::AngleAxisd(mean_r.transpose() * truth.linear()).angle() * 180 / M_PI;
    INFO((filter ? "with" : "without") << " the filter: jitter RMS " << t_rms * 1000 << " mm, " << r_rms
                                      << " deg (thesis 0.031 mm, 0.024 deg); mean pose off the truth by " << bias_t * 1000 << " mm, "
                                      << bias_r << " deg");
    CHECK(lost == 0);
    CHECK(bias_t < 0.03e-3);  // measured 0.007 mm
    CHECK(bias_r < 0.05);     // and 0.016 degrees
    // The issue's targets; with sub-pixel edges even the unfiltered measurements meet them.
    CHECK(t_rms < 0.05e-3);
    CHECK(r_rms < 0.03);
  }
}

GPU_TEST_CASE("an occluder over much of the object lowers confidence without losing track", "[track][tracker]") {
  const render::Scene scene = render::loadScene(std::string(SENSABLE_SCENES_DIR) + "/stairs_white.json");
  const Eigen::Vector3d target = render::sceneTarget(scene);
  std::vector<render::CameraSample> samples;
  for (int i = 0; i < 45; ++i) samples.push_back({i / 30.0, render::lookAt(target + Eigen::Vector3d(-1.6, -0.4, 0.9), target)});
  render::Model pole;
  pole.meshes.push_back(render::box({0.25f, 0.25f, 2.0f}));
  pole.nodes.push_back({"pole", -1, Eigen::Affine3f::Identity(), {0}, {}});
  // The pole sweeps across between the camera and the stairs, covering a large part
  // of them in the middle frames.
  const auto frames = runTracker(scene, {"stairs"}, samples, {640, 480, 600, 600, 319.5, 239.5, {}}, {}, 1.0,
                                 [&](std::size_t f, std::vector<render::Instance>& all) {
                                   Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
                                   at.translation() = Eigen::Vector3d(-0.6, -0.9 + 0.04 * double(f), 0);
                                   all.push_back({-1, at, 99});
                                 },
                                 &pole);
  int lost = 0;
  double min_confidence = 1, first_confidence = frames.front().results[0].confidence, worst_error = 0;
  for (const auto& f : frames) {
    lost += f.results[0].state == track::TrackState::Lost;
    min_confidence = std::min(min_confidence, f.results[0].confidence);
    worst_error = std::max(worst_error, (f.results[0].cam_T_obj.translation() - f.truth[0].translation()).norm());
  }
  INFO("confidence first " << first_confidence << ", lowest " << min_confidence << "; worst error " << worst_error * 1000 << " mm, lost " << lost);
  CHECK(min_confidence < 0.8 * first_confidence);
  CHECK(lost <= 5);  // at most a few frames while the pole covers most of the stairs
  CHECK((frames.back().results[0].cam_T_obj.translation() - frames.back().truth[0].translation()).norm() < 0.01);
}

GPU_TEST_CASE("two objects overlapping in view are both tracked, hiding nodes by rays or by a depth render", "[track][tracker]") {
  const render::Scene scene = render::loadScene(std::string(SENSABLE_SCENES_DIR) + "/table_top.json");
  // Looking from beyond the carton towards the sake box, a little to the side, so the
  // carton covers part of the box; the camera drifts sideways.
  const Eigen::Vector3d carton(-0.2, 0.1, 0.85), sake(0.25, -0.1, 0.9);
  const Eigen::Vector3d away = (carton - sake).normalized();
  std::vector<render::CameraSample> samples;
  for (int i = 0; i < 45; ++i) {
    const Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(away) * (0.06 + 0.002 * i);
    samples.push_back({i / 30.0, render::lookAt(carton + 0.35 * away + side + Eigen::Vector3d(0, 0, 0.12), 0.5 * (carton + sake))});
  }
  for (const int raycast_triangles : {256, 0}) {
  INFO("nodes.raycast_triangles " << raycast_triangles);
  track::TrackerConfig config;
  config.nodes.raycast_triangles = raycast_triangles;
  const auto frames = runTracker(scene, {"tea_carton", "sake_box"}, samples, {640, 480, 600, 600, 319.5, 239.5, {}}, config, 1.0);
  for (int o = 0; o < 2; ++o) {
    int lost = 0;
    double sum = 0;
    for (const auto& f : frames) {
      lost += f.results[std::size_t(o)].state == track::TrackState::Lost;
      sum += (f.results[std::size_t(o)].cam_T_obj.translation() - f.truth[std::size_t(o)].translation()).norm() /
             f.truth[std::size_t(o)].translation().norm();
    }
    INFO("object " << o << ": lost " << lost << ", mean error " << 100 * sum / double(frames.size()) << " %");
    // The carton in front is tracked cleanly; the box it partly hides less well.
    CHECK(lost <= (o == 0 ? 0 : 2));
    CHECK(sum / double(frames.size()) < (o == 0 ? 0.004 : 0.05));  // measured 0.10-0.11 % and 2.1-2.5 %
  }
  }
}

GPU_TEST_CASE("walking head camera: no loss, and the filter's prediction lowers the error", "[track][tracker]") {
  const render::Scene scene = render::loadScene(std::string(SENSABLE_SCENES_DIR) + "/stairs_white.json");
  const auto samples = sceneTrajectory(scene, "walking", 2);
  double mean_error[2] = {0, 0};
  for (const bool filter : {false, true}) {
    track::TrackerConfig config;
    config.use_filter = filter;
    config.filter.frame = track::MotionFrame::Camera;
    config.filter.process_noise = 1.0;  // a walking robot's head
    const auto frames = runTracker(scene, {"stairs"}, samples, {640, 480, 600, 600, 319.5, 239.5, {}}, config, 1.0);
    int lost = 0;
    for (const auto& f : frames) {
      lost += f.results[0].state == track::TrackState::Lost;
      mean_error[filter] += (f.results[0].cam_T_obj.translation() - f.truth[0].translation()).norm() / double(frames.size());
    }
    INFO((filter ? "with" : "without") << " the filter: lost " << lost << ", mean error " << mean_error[filter] * 1000 << " mm");
    CHECK(lost == 0);
  }
  INFO("mean error without the filter " << mean_error[0] * 1000 << " mm, with " << mean_error[1] * 1000 << " mm");
  CHECK(mean_error[1] < mean_error[0]);
  CHECK(mean_error[1] < 0.005);  // measured 1.5 mm
}

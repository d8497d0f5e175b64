#include "engine/render/sequence.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "engine/core/error.h"
#include "engine/core/file_exists.h"
#include "engine/geometry/projection.h"
#include "engine/render/camera_image.h"
#include "engine/render/edge_model.h"
#include "engine/render/renderer.h"
#include "engine/render/shapes.h"

namespace sensable::render {
namespace {

namespace fs = std::filesystem;

std::string poseCsv(const Eigen::Isometry3d& p) {
  const Eigen::Quaterniond q(p.linear());
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, "%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f", p.translation().x(), p.translation().y(),
                p.translation().z(), q.x(), q.y(), q.z(), q.w());
  return buffer;
}

Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::Quaterniond(a.linear()).slerp(s, Eigen::Quaterniond(b.linear())).toRotationMatrix();
  p.translation() = (1 - s) * a.translation() + s * b.translation();
  return p;
}

// The ground-truth edges of the tracked objects, visible against the pinhole depth,
// drawn through the real (distorted) camera.
void drawOverlay(cv::Mat& frame, const Scene& scene, const std::vector<EdgeModel>& edges, const Eigen::Isometry3d& cam_T_world,
                 const geometry::CameraModel& camera, const geometry::CameraModel& pinhole, const RenderResult& depth) {
  for (const SceneObject& o : scene.objects) {
    if (!o.tracked) continue;
    const Eigen::Isometry3d cam_T_obj = cam_T_world * o.world_T_object;
    for (const ModelEdge& e : edges[std::size_t(o.model)].edgesAt(cam_T_obj)) {
      constexpr int kSamples = 24;
      cv::Point2f previous;
      bool previous_visible = false;
      for (int i = 0; i <= kSamples; ++i) {
        const Eigen::Vector3d p = cam_T_obj * (e.a + (e.b - e.a) * (float(i) / kSamples)).cast<double>();
        bool visible = p.z() > 0.01;
        if (visible) {
          const Eigen::Vector2d q = geometry::projectToPixel(pinhole, p);
          const int col = int(std::lround(q.x())), row = int(std::lround(q.y()));
          if (col >= 0 && row >= 0 && col < depth.width && row < depth.height) {
            const float z = depth.depth[std::size_t(row) * std::size_t(depth.width) + std::size_t(col)];
            visible = !std::isfinite(z) || p.z() <= double(z) * 1.01 + 0.005;
          }
        }
        cv::Point2f here;
        if (visible) {
          const Eigen::Vector2d d = geometry::projectToPixel(camera, p);
          here = cv::Point2f(float(d.x()), float(d.y()));
          if (previous_visible) cv::line(frame, previous, here, cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
        }
        previous = here;
        previous_visible = visible;
      }
    }
  }
}

}  // namespace

Eigen::Vector3d sceneTarget(const Scene& scene) {
  Bounds b;
  for (const SceneObject& o : scene.objects) {
    if (!o.tracked) continue;
    const Bounds mb = scene.models[std::size_t(o.model)].bounds();
    if (mb.empty) continue;
    b.add((o.world_T_object * mb.min.cast<double>()).cast<float>());
    b.add((o.world_T_object * mb.max.cast<double>()).cast<float>());
  }
  if (b.empty) throw InputError(scene.source, "objects", "has no tracked object to look at");
  return (0.5f * (b.min + b.max)).cast<double>();
}

SequenceReport writeSequence(gpu::Context& context, const Scene& scene, const std::vector<CameraSample>& trajectory,
                             const SequenceOptions& options, const std::string& directory) {
  const geometry::CameraModel& camera = options.camera;
  camera.validate("sequence camera");
  if (trajectory.empty()) throw InputError("sequence", "trajectory", "has no frames");
  if (options.format != "png" && options.format != "uyvy" && options.format != "uyyvyy")
    throw InputError("sequence", "format", "unknown frame format '" + options.format + "' (png, uyvy or uyyvyy)");
  if ((options.format == "uyvy" && camera.width % 2) || (options.format == "uyyvyy" && camera.width % 4))
    throw InputError("sequence", "width", options.format + " needs a width that is a multiple of " +
                                              (options.format == "uyvy" ? std::string("2") : std::string("4")));
  if (!(options.noise_sigma >= 0 && options.noise_sigma <= 100)) throw InputError("sequence", "noise", "must be in [0, 100]");
  if (!(options.motion_blur >= 0 && options.motion_blur <= 1)) throw InputError("sequence", "motion_blur", "must be in [0, 1]");
  if (!(options.exposure_change >= 0 && options.exposure_change < 1)) throw InputError("sequence", "exposure", "must be in [0, 1)");
  if (fileExists(directory)) throw InputError(directory, "output directory", "exists already; remove it or choose another");

  const LensWarp warp(camera);
  const geometry::CameraModel pinhole = warp.renderCamera(camera);
  Renderer renderer(context, {pinhole.width, pinhole.height, kRenderColour | kRenderDepth});
  std::vector<int> model_ids;
  for (const Model& m : scene.models) model_ids.push_back(renderer.addModel(m));
  std::vector<EdgeModel> edges;
  if (options.overlay)
    for (const Model& m : scene.models) edges.push_back(EdgeModel::build(m));
  Model pole;
  pole.meshes.push_back(box({0.12f, 0.12f, 2.4f}));
  pole.materials.push_back({"occluder", Eigen::Vector4f(0.35f, 0.3f, 0.3f, 1), -1});
  pole.meshes[0].material = 0;
  pole.nodes.push_back({"occluder", -1, Eigen::Affine3f::Identity(), {0}, {}});
  const int pole_id = renderer.addModel(pole);
  const Eigen::Vector3d target = sceneTarget(scene);

  const fs::path partial = directory + ".partial";
  fs::remove_all(partial);
  fs::create_directories(partial / "frames");
  SequenceReport report;
  try {
    std::ofstream gt(partial / "ground_truth.csv"), traj(partial / "trajectory.csv");
    gt << "frame,time,object,tx,ty,tz,qx,qy,qz,qw\n";
    traj << "frame,time,tx,ty,tz,qx,qy,qz,qw\n";
    const double dt = trajectory.size() > 1 ? trajectory[1].time - trajectory[0].time : 1.0 / 30;
    std::vector<double> seconds;
    cv::RNG rng(options.seed);
    for (std::size_t f = 0; f < trajectory.size(); ++f) {
      const auto start = std::chrono::steady_clock::now();
      const CameraSample& s = trajectory[f];
      const Eigen::Isometry3d& next = f + 1 < trajectory.size() ? trajectory[f + 1].world_T_cam : s.world_T_cam;
      const int sub_frames = options.motion_blur > 0 ? 5 : 1;
      cv::Mat accumulated = cv::Mat::zeros(pinhole.height, pinhole.width, CV_32FC3);
      RenderResult sharp;
      for (int k = 0; k < sub_frames; ++k) {
        const double along = sub_frames == 1 ? 0 : options.motion_blur * double(k) / double(sub_frames - 1);
        const Eigen::Isometry3d world_T_cam = interpolate(s.world_T_cam, next, along);
        std::vector<Instance> instances;
        for (const SceneObject& o : scene.objects) instances.push_back({model_ids[std::size_t(o.model)], o.world_T_object, o.id});
        if (options.occluder) {  // 45% of the way to the target, sweeping sideways every 4 s
          const Eigen::Vector3d eye = s.world_T_cam.translation(), towards = target - eye;
          const Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(towards).normalized();
          Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
          at.translation() = eye + 0.45 * towards + 0.6 * std::sin(2 * M_PI * (s.time + dt * along) / 4) * side;
          at.translation().z() = 0;
          instances.push_back({pole_id, at, 0xFFFFu});
        }
        PerspectiveView view{pinhole, world_T_cam.inverse(), 0.02, 100};
        RenderResult r = renderer.render(view, instances);
        const cv::Mat rgba(pinhole.height, pinhole.width, CV_8UC4, r.rgba.data());
        cv::Mat bgr;
        cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
        cv::accumulate(bgr, accumulated);
        if (k == 0) sharp = std::move(r);
      }
      const double gain = (1 + options.exposure_change * std::sin(2 * M_PI * s.time / 5)) / double(sub_frames);
      cv::Mat image;
      accumulated.convertTo(image, CV_32FC3, gain);
      if (warp.active) cv::remap(image, image, warp.map_x, warp.map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
      if (options.noise_sigma > 0) {
        cv::Mat noise(image.size(), CV_32FC3);
        rng.fill(noise, cv::RNG::NORMAL, 0, options.noise_sigma);
        image += noise;
      }
      cv::Mat frame;
      image.convertTo(frame, CV_8UC3);
      const Eigen::Isometry3d cam_T_world = s.world_T_cam.inverse();
      if (options.overlay) drawOverlay(frame, scene, edges, cam_T_world, camera, pinhole, sharp);
      char name[32];
      std::snprintf(name, sizeof name, "%06zu.%s", f, options.format.c_str());
      const fs::path file = partial / "frames" / name;
      if (options.format == "png") {
        if (!cv::imwrite(file.string(), frame)) throw Error("cannot write " + file.string());
      } else {
        const std::vector<std::uint8_t> yuv = toYuv(frame, options.format);
        std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(yuv.data()), std::streamsize(yuv.size()));
      }
      traj << f << "," << s.time << "," << poseCsv(s.world_T_cam) << "\n";
      for (const SceneObject& o : scene.objects)
        if (o.tracked) gt << f << "," << s.time << "," << o.name << "," << poseCsv(cam_T_world * o.world_T_object) << "\n";
      seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    cv::FileStorage calibration((partial / "camera.yaml").string(), cv::FileStorage::WRITE);
    calibration << "image_width" << camera.width << "image_height" << camera.height;
    calibration << "camera_matrix" << cv::Mat(cv::Matx33d(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1));
    calibration << "distortion_coefficients" << cv::Mat(camera.distortion.empty() ? std::vector<double>(5, 0.0) : camera.distortion).reshape(1, 1);
    calibration.release();
    nlohmann::json meta;
    meta["scene"] = scene.source;
    meta["frames"] = trajectory.size();
    meta["format"] = options.format;
    meta["width"] = camera.width;
    meta["height"] = camera.height;
    meta["fps"] = 1.0 / dt;
    meta["noise_sigma"] = options.noise_sigma;
    meta["motion_blur"] = options.motion_blur;
    meta["exposure_change"] = options.exposure_change;
    meta["occluder"] = options.occluder;
    meta["overlay"] = options.overlay;
    meta["tracked_objects"] = nlohmann::json::array();
    for (const SceneObject& o : scene.objects)
      if (o.tracked) meta["tracked_objects"].push_back(o.name);
    std::ofstream(partial / "sequence.json") << meta.dump(2) << "\n";
    if (!gt || !traj) throw Error("cannot write the ground truth under " + partial.string());
    gt.close();
    traj.close();
    fs::rename(partial, directory);
    std::sort(seconds.begin(), seconds.end());
    report.frames = int(trajectory.size());
    report.seconds_per_frame = seconds[seconds.size() / 2];
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(partial, ignored);
    throw;
  }
  return report;
}

}  // namespace sensable::render

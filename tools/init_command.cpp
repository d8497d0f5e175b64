#include "tools/cli_errors.h"
#include "tools/cli_options.h"
#include "tools/init_command.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "engine/core/error.h"
#include "engine/geometry/camera.h"
#include "engine/geometry/pose_io.h"
#include "engine/gpu/context.h"
#include "engine/init/initializer.h"
#include "engine/init/photo_texture.h"
#include "engine/render/model_loaders.h"
#include "engine/render/save_gltf.h"
#include "tools/tracking_inputs.h"

namespace sensable::tools {
namespace {

// The image, and the camera (whose file may leave the size to the image), checked against each other.
std::pair<cv::Mat, geometry::CameraModel> readImage(const std::string& path, int flags, const std::string& camera_path) {
  const cv::Mat image = cv::imread(path, flags);
  if (image.empty()) throw InputError(path, "--image", "cannot be read as an image");
  geometry::CameraModel camera = geometry::loadCamera(camera_path, image.cols, image.rows);
  if (image.cols != camera.width || image.rows != camera.height)
    throw InputError(path, "image size", std::to_string(image.cols) + "x" + std::to_string(image.rows) + " is not the camera's " +
                                             std::to_string(camera.width) + "x" + std::to_string(camera.height));
  return {image, camera};
}

gpu::Context openContext(const std::string& device) {
  gpu::ContextOptions options;
  options.device = device;
  return gpu::Context(options);
}

}  // namespace

void addViewOptions(CLI::App& app, ViewOptions& v) {
  init::ViewSphere& s = v.sphere;
  app.add_option("--views", s.views, "model views rendered for initialisation")->capture_default_str()->check(inRange(1, 4096));
  app.add_option("--min-elevation", s.min_elevation_deg, "lowest view elevation above the model's x-y plane, degrees")->capture_default_str()->check(inRange(-90, 90));
  app.add_option("--max-elevation", s.max_elevation_deg, "highest view elevation, degrees")->capture_default_str()->check(inRange(-90, 90));
  app.add_option("--min-azimuth", s.min_azimuth_deg, "view azimuth range start, degrees")->capture_default_str()->check(inRange(-360, 360));
  app.add_option("--max-azimuth", s.max_azimuth_deg, "view azimuth range end, degrees")->capture_default_str()->check(inRange(-360, 720));
  app.add_option("--fill", s.fill, "fraction of the image the model's bounding sphere spans in the views")->capture_default_str()->check(inRange(0.01, 1));
  app.add_option("--ratio", v.ratio, "Lowe's ratio test (0.8 for repetitive textures)")->capture_default_str()->check(inRange(0.01, 1));
}

void applyViewOptions(const ViewOptions& v, init::InitOptions& options) {
  options.views = v.sphere;
  options.match.ratio = v.ratio;
}

void addInitOptions(CLI::App& app, InitCommandOptions& o) {
  app.add_option("--model", o.model, "textured model (.gltf, .glb, or SCENE.json#OBJECT; photo-texture makes one from a photo)")->required();
  app.add_option("--camera", o.camera, "calibration: OpenCV YAML/XML, ROS camera_info YAML or ViSP XML")->required();
  app.add_option("--image", o.image, "the image to find the model in")->required();
  addViewOptions(app, o.views);
  app.add_option("--pose-out", o.pose_out, "write the pose as a 4x4 row-major cam_T_obj (for track --init-pose)");
  app.add_option("--json", o.json, "write the result as JSON");
  app.add_option("--cache-dir", o.cache_dir, "where the views' features are cached ('off': nowhere)");
  addDeviceOption(app, o.device);
}

int runInit(const InitCommandOptions& o) {
  const auto [gray, camera] = readImage(o.image, cv::IMREAD_GRAYSCALE, o.camera);
  const render::Model model = loadModelSpec(o.model).second;
  gpu::Context context = openContext(o.device);
  init::InitOptions options;
  applyViewOptions(o.views, options);
  options.cache_dir = o.cache_dir;
  init::Initializer initializer(context, model, camera, options);
  const init::InitResult r = initializer.initialise({gray.data, gray.total()});
  nlohmann::json json = {{"ok", r.ok}, {"image_features", r.image_features}, {"view", r.view}, {"matches", r.matches},
                         {"inliers", r.inliers}, {"verified", r.verified}, {"rms_px", r.rms_px}, {"method", r.method},
                         {"ms", {{"sift", r.sift_ms}, {"match", r.match_ms}, {"pose", r.pose_ms}}}};
  if (r.ok) {
    const Eigen::Matrix4d m = r.cam_T_obj.matrix();
    std::printf("cam_T_obj (view %d of %zu, %s; %d image features, %d matches, %d verified, %.2f px RMS):\n", r.view,
                initializer.views().size(), r.method.c_str(), r.image_features, r.matches, r.verified, r.rms_px);
    for (int i = 0; i < 4; ++i) std::printf("  %12.8f %12.8f %12.8f %12.8f\n", m(i, 0), m(i, 1), m(i, 2), m(i, 3));
    const Eigen::AngleAxisd aa(r.cam_T_obj.linear());
    const Eigen::Vector3d tu = aa.angle() * aa.axis(), t = r.cam_T_obj.translation();
    std::printf("ViSP .pos: %.8f %.8f %.8f %.8f %.8f %.8f\n", t.x(), t.y(), t.z(), tu.x(), tu.y(), tu.z());
    json["cam_T_obj"] = std::vector<double>(m.data(), m.data() + 16);  // column-major
    if (!o.pose_out.empty()) {
      std::ofstream out(o.pose_out);
      if (!out) throw InputError(o.pose_out, "--pose-out", "cannot be written");
      for (int i = 0; i < 4; ++i) {
        char line[128];
        std::snprintf(line, sizeof line, "%.10f %.10f %.10f %.10f\n", m(i, 0), m(i, 1), m(i, 2), m(i, 3));
        out << line;
      }
    }
  } else {
    std::printf("%s\n", r.why.c_str());
    json["why"] = r.why;
  }
  std::printf("times: SIFT %.1f ms, matching %.1f ms, pose and verification %.1f ms%s\n", r.sift_ms, r.match_ms, r.pose_ms,
              initializer.loadedFromCache() ? " (views from the cache)" : "");
  if (!o.json.empty()) {
    std::ofstream out(o.json);
    if (!out) throw InputError(o.json, "--json", "cannot be written");
    out << json.dump(2) << "\n";
  }
  return r.ok ? 0 : 2;
}

void addPhotoTextureOptions(CLI::App& app, PhotoTextureOptions& o) {
  app.add_option("--model", o.model, "the untextured model (.cao, .wrl, .gltf, .glb)")->required();
  app.add_option("--camera", o.camera, "the photo's calibration")->required();
  app.add_option("--image", o.image, "the photo (gray or colour)")->required();
  app.add_option("--pose", o.pose, "the model's cam_T_obj in the photo: 4x4 row-major or ViSP .pos")->required();
  app.add_option("-o,--output", o.output, "the textured model to write (.gltf)")->required();
  app.add_option("--subdivisions", o.subdivisions, "per triangle edge, for the perspective mapping")->capture_default_str()->check(inRange(1, 64));
  addDeviceOption(app, o.device);
}

int runPhotoTexture(const PhotoTextureOptions& o) {
  if (std::filesystem::path(o.output).extension() != ".gltf") throw InputError(o.output, "--output", "must end in .gltf");
  const auto [image, camera] = readImage(o.image, cv::IMREAD_UNCHANGED, o.camera);
  cv::Mat pixels;
  int channels = 1;
  if (image.channels() == 1) pixels = image;
  else cv::cvtColor(image, pixels, image.channels() == 4 ? cv::COLOR_BGRA2RGB : cv::COLOR_BGR2RGB), channels = 3;
  if (pixels.depth() != CV_8U) throw InputError(o.image, "--image", "must be 8 bits per channel");
  const std::vector<std::uint8_t> photo(pixels.data, pixels.data + pixels.total() * std::size_t(channels));
  gpu::Context context = openContext(o.device);
  init::PhotoTextureOptions options;
  options.subdivisions = o.subdivisions;
  const init::PhotoTextured t =
      init::photoTexture(context, render::loadModel(o.model), camera, photo, channels, geometry::loadPose(o.pose), options);
  render::saveGltf(t.model, o.output);
  std::printf("wrote %s: %d triangles textured from the photo, %d unseen (plain)\n", o.output.c_str(), t.seen_triangles, t.unseen_triangles);
  return 0;
}

}  // namespace sensable::tools

#include "tools/tracking_inputs.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "engine/core/error.h"
#include "engine/geometry/camera.h"
#include "engine/geometry/pose_io.h"
#include "engine/render/model_loaders.h"
#include "engine/render/scene.h"

namespace sensable::tools {
namespace {

// Frame times from a file: one number per line, '#' comments.
std::vector<double> frameTimes(const std::string& path) {
  std::vector<double> t;
  std::ifstream in(path);
  if (!in) throw InputError(path, "timestamps", "cannot be opened");
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    line = line.substr(0, line.find('#'));
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      std::size_t used = 0;
      const double v = std::stod(line, &used);
      if (line.find_first_not_of(" \t\r", used) != std::string::npos || !std::isfinite(v)) throw std::invalid_argument(line);
      if (!t.empty() && !(v > t.back())) throw InputError(path + ":" + std::to_string(number), "timestamp", "must increase");
      t.push_back(v);
    } catch (const InputError&) {
      throw;
    } catch (const std::exception&) {
      throw InputError(path + ":" + std::to_string(number), "timestamp", "'" + line + "' is not a number");
    }
  }
  return t;
}

}  // namespace

std::pair<std::string, render::Model> loadModelSpec(const std::string& spec) {
  const auto hash = spec.rfind(".json#");
  if (hash == std::string::npos) return {std::filesystem::path(spec).stem().string(), render::loadModel(spec)};
  const std::string scene_path = spec.substr(0, hash + 5), object = spec.substr(hash + 6);
  render::Scene scene = render::loadScene(scene_path);
  const int index = scene.findObject(object);
  if (index < 0) throw InputError(scene_path, "objects", "has no object named '" + object + "'");
  return {object, std::move(scene.models[std::size_t(scene.objects[std::size_t(index)].model)])};
}

double TrackingInputs::timeOf(std::size_t f) const {
  if (times.empty()) return double(f) / fps;
  if (f >= times.size())
    throw InputError(timestamps_path, "timestamps", "has " + std::to_string(times.size()) + " times, but there are more frames");
  return times[f];
}

TrackingInputs openTrackingInputs(const SequenceSource& s, track::TrackerConfig config) {
  if (s.models.size() != s.init_poses.size())
    throw InputError("initial poses", std::to_string(s.init_poses.size()) + " given",
                     "need one per model (" + std::to_string(s.models.size()) + ")");
  if (!(s.fps > 0)) throw InputError("fps", std::to_string(s.fps), "must be positive");
  TrackingInputs in;
  switch (s.kind) {
    case SequenceSource::Kind::Images: in.frames = openImages(s.path, s.first); break;
    case SequenceSource::Kind::Video: in.frames = openVideo(s.path); break;
    case SequenceSource::Kind::Raw: {
      int w = s.width, h = s.height;
      if (w <= 0 || h <= 0) {
        const geometry::CameraModel camera = geometry::loadCamera(s.camera);
        w = camera.width, h = camera.height;
      }
      in.frames = openRawStream(s.path, s.format, w, h);
      break;
    }
  }
  in.fps = s.fps;
  in.timestamps_path = s.timestamps;
  if (!s.timestamps.empty()) in.times = frameTimes(s.timestamps);
  config.camera = geometry::loadCamera(s.camera, in.frames->width(), in.frames->height());
  config.format = in.frames->format();
  if (config.camera.width != in.frames->width() || config.camera.height != in.frames->height())
    throw InputError(s.camera, "image size", "is " + std::to_string(config.camera.width) + "x" + std::to_string(config.camera.height) +
                                                 " but the frames are " + std::to_string(in.frames->width()) + "x" +
                                                 std::to_string(in.frames->height()));
  in.config = config;
  for (std::size_t i = 0; i < s.models.size(); ++i) {
    auto [name, model] = loadModelSpec(s.models[i]);
    std::optional<Eigen::Isometry3d> pose;  // none for "auto": found by initialisation
    if (s.init_poses[i] != "auto") pose = geometry::loadPose(s.init_poses[i]);
    in.objects.push_back({name, std::move(model), pose});
  }
  return in;
}

}  // namespace sensable::tools

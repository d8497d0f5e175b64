#pragma once
// What a tracking run reads, from `sensable track`'s options or a benchmark suite's
// sequence: the frames, their times, the camera (checked against the frame size), the
// models and their initial poses.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/image/pixel_format.h"
#include "engine/track/tracker.h"
#include "tools/frame_source.h"

namespace sensable::tools {

struct SequenceSource {
  enum class Kind { Images, Video, Raw };
  Kind kind = Kind::Images;
  std::string path;  // printf pattern or glob (images), file (video, raw)
  int first = 0;     // images: the first index of a pattern
  image::PixelFormat format = image::PixelFormat::Gray8;  // raw
  int width = 0, height = 0;  // raw; zero: the camera file's size
  std::string camera;
  std::string timestamps;  // one time in seconds per frame; empty: 1 / fps apart
  double fps = 30;
  // Model files, or "SCENE.json#OBJECT": the model of a scene's object. An initial
  // pose "auto" leaves the object to automatic initialisation.
  std::vector<std::string> models, init_poses;
};

struct TrackingInputs {
  std::unique_ptr<FrameSource> frames;
  std::vector<double> times;  // from the timestamps file; empty without one
  double fps = 30;
  std::string timestamps_path;
  track::TrackerConfig config;  // the given one with the camera and the frame format set
  std::vector<track::TrackedObject> objects;
  // The time of frame f; InputError once a timestamps file runs out.
  double timeOf(std::size_t f) const;
};

// A model file, or "SCENE.json#OBJECT" (a scene's object), with its name: the file's
// stem or the object's.
std::pair<std::string, render::Model> loadModelSpec(const std::string& spec);

// Opens everything, refusing (InputError, naming the file) a camera whose size is not
// the frames', a pose count that does not match the models, or a bad timestamps file.
TrackingInputs openTrackingInputs(const SequenceSource& source, track::TrackerConfig config);

}  // namespace sensable::tools

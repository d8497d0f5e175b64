#pragma once
// A benchmark suite for `sensable bench run SUITE.yaml`: the recorded sequences to
// track, each with its frames, camera, models, initial poses, optional ground truth
// and tracker overrides. For example:
//
//   suite: default
//   sequences:
//     - name: visp-cube
//       images: cube/image%04d.pgm        # or  video: FILE  or  raw: {path: FILE, format: uyvy}
//       camera: cube.xml                  # ViSP .xml or the project's camera YAML
//       models: cube.cao                  # one path, or a list for several objects
//       init: cube.0.pos                  # one pose file per model, or auto (found in the frames)
//       fps: 30                           # or  timestamps: FILE (one time in seconds per line)
//       ground_truth: {format: tum, path: cube_gt.txt}   # or a list, one per model
//       config: {tracker: {roi_margin: 8}}                 # keys of tools/tracker_defaults.yaml
//
// A sequence may instead be rendered by the project's own renderer, with ground truth,
// on first use into a cache directory:
//
//     - name: stairs-semicircle
//       synthetic: {scene: ../../scenes/stairs_white.json, trajectory: semicircle,
//                   width: 640, height: 480, duration: 6, noise: 2}
//
// (also fps, motion_blur, exposure, occluder, seed; see `sensable render-sequence`).
// Its models are the scene's tracked objects, started at their true first poses, or
// found by automatic initialisation with `init: auto`.
//
// Automatic initialisation (`init: auto`, for every model or per model in a list) and
// re-acquisition take their options from `auto_init`, all optional:
//
//       auto_init: {models: cube_textured.gltf,   # textured models to find, per model ("-": the model itself)
//                   views: 16, min_elevation: -80, max_elevation: 80, min_azimuth: 0, max_azimuth: 360,
//                   fill: 0.3, ratio: 0.6,        # see `sensable init --help`
//                   reacquire: true, lost_frames: 5}
//
// Paths are relative to the suite file. loadSuite refuses unknown keys, wrong types,
// missing files and duplicate names with one message naming the suite file and the
// key, e.g. "suite.yaml: sequences[1].camera: cube.xml does not exist".
#include <optional>
#include <string>
#include <vector>

#include "engine/eval/reference_poses.h"
#include "engine/image/pixel_format.h"
#include "engine/init/view_sphere.h"

namespace sensable::bench {

struct SuiteFrames {
  enum class Kind { Images, Video, Raw };
  Kind kind = Kind::Images;
  std::string path;  // the printf pattern for images; the file otherwise
  int first = 0;     // images: the index of the first frame
  image::PixelFormat format = image::PixelFormat::Gray8;  // raw: the pixel format (size from the camera)
};

struct SuiteSynthetic {
  std::string scene, trajectory;
  int width = 640, height = 480;
  double fps = 30, duration = 0;  // duration 0: the trajectory's own
  double noise = 0, motion_blur = 0, exposure = 0;
  bool occluder = false;
  unsigned seed = 1;
};

struct SuiteAutoInit {
  std::vector<std::string> models;  // empty, or one per model: textured models to find ("-": the model itself)
  init::ViewSphere views;
  double ratio = 0.6;
  bool reacquire = false;
  int lost_frames = 5;
};

struct SuiteSequence {
  std::string name;
  std::optional<SuiteSynthetic> synthetic;  // set: the fields below but config are unused
  SuiteFrames frames;
  std::string camera;
  std::vector<std::string> models;
  std::vector<std::string> init;  // one pose file per model, or "auto"
  SuiteAutoInit auto_init;
  double fps = 30;
  std::string timestamps;  // empty: frames are 1 / fps apart
  std::vector<eval::ReferenceSpec> ground_truth;  // empty, or one per model
  std::string config;  // tracker overrides as YAML text (track::parseTrackerConfig), already checked
  std::string where;   // "suite.yaml: sequences[i]", for messages
};

struct Suite {
  std::string name;
  std::string path;
  std::vector<SuiteSequence> sequences;
};

Suite loadSuite(const std::string& path);

}  // namespace sensable::bench

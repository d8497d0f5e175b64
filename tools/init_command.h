#pragma once
// `sensable init`: automatic initialisation of one model from one image, printing the
// pose, the inlier counts and the chosen view; and `sensable photo-texture`: the
// thesis's photo-matching step, a textured glTF model from a photo at a known pose.
#include <CLI/CLI.hpp>

#include <string>

#include "engine/init/view_sphere.h"

namespace sensable::init {
struct InitOptions;
}

namespace sensable::tools {

struct ViewOptions {
  init::ViewSphere sphere;
  double ratio = 0.6;  // Lowe's ratio test
};

struct InitCommandOptions {
  std::string model, camera, image, pose_out, json, device, cache_dir;
  ViewOptions views;
};

struct PhotoTextureOptions {
  std::string model, camera, image, pose, output, device;
  int subdivisions = 8;
};

// The view options' flags (--views, --min-elevation, ..., --ratio), shared with track.
void addViewOptions(CLI::App& app, ViewOptions& views);
void applyViewOptions(const ViewOptions& views, init::InitOptions& options);
void addInitOptions(CLI::App& app, InitCommandOptions& options);
int runInit(const InitCommandOptions& options);  // 0: a pose; 2: could not initialise (the reason printed)
void addPhotoTextureOptions(CLI::App& app, PhotoTextureOptions& options);
int runPhotoTexture(const PhotoTextureOptions& options);

}  // namespace sensable::tools
